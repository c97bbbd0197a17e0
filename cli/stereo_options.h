// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <CLI/CLI.hpp>

#include "dense_stereo/refractive_stereo.h"
#include "number_checks.h"

namespace hullmap::cli {

// The depth range, disparity levels and the matcher's settings, as every stereo command takes them.
inline void addStereoOptions(CLI::App* command, RefractiveStereoOptions* options) {
  command->add_option("--min-depth-m", options->min_depth_m, "nearest depth searched")
      ->check(finiteIn(0.01, 100, "m"))
      ->capture_default_str();
  command->add_option("--max-depth-m", options->max_depth_m, "farthest depth searched")
      ->check(finiteIn(0.01, 100, "m"))
      ->capture_default_str();
  command->add_option("--disparities", options->matching.disparities, "disparity levels searched from the far end")
      ->check(CLI::Range(16, 512))
      ->capture_default_str();
  SemiGlobalOptions& matching = options->matching;
  command->add_option("--blur-px", matching.prefilter_sigma_px, "sigma of the Gaussian blur before the census, px (0: none)")
      ->check(finiteIn(0.0, 5.0, "px"))
      ->capture_default_str();
  command->add_option("--census-step-px", matching.census_step_px, "between the census window's 9 x 7 samples, px")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  command->add_option("--p1", matching.p1, "penalty for a change of one disparity, census bits")
      ->check(CLI::Range(1, 60))
      ->capture_default_str();
  command->add_option("--p2", matching.p2, "penalty for a larger jump, census bits (lowered across intensity edges)")
      ->check(CLI::Range(2, 255))
      ->capture_default_str();
  command->add_option("--uniqueness", matching.uniqueness,
                      "the best aggregated cost at least this fraction below the next")
      ->check(finiteIn(0.0, 0.5))
      ->capture_default_str();
  command->add_option("--texture-bits", matching.least_cost_contrast,
                      "census bits between the best and the mean matching cost, at least")
      ->check(CLI::Range(0, 30))
      ->capture_default_str();
  command->add_option("--speckle-px", matching.speckle_px,
                      "islands of consistent disparity smaller than this are dropped")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  SubpixelRefinementOptions& refinement = options->refinement;
  command->add_flag("!--no-refine", refinement.enabled,
                    "keep the matcher's disparities (no sub-pixel alignment on the grey values)");
  command->add_option("--refine-radius-px", refinement.window_radius_px,
                      "half the side of the window aligned for the sub-pixel disparity, px")
      ->check(CLI::Range(1, 15))
      ->capture_default_str();
}

}  // namespace hullmap::cli
