// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>
#include <memory>
#include <optional>
#include <string>

#include "dataset/dive.h"
#include "optics/ctd_log.h"
#include "rig/rig_file.h"

namespace hullmap {

// A dive folder as every stage reads it. It is loaded only after the whole
// of `hullmap dive check` (checkDive) finds nothing wrong, so that no stage
// reads a file outside the folder, takes a 16-bit image for an 8-bit one,
// or works on frames out of order, a broken CTD log or no frames at all:
// whatever the check refuses, every stage refuses. Checking decodes every
// image once more than a stage needs (about 25 ms a 1024 x 768 PNG, some
// 10 % of a stereo run); a reader that trusted headers alone would miss
// the truncated files the check exists to find, and a stage would find
// them only after hours of work on the frames before.
struct LoadedDive {
  std::string folder;
  Dive dive;
  // The rig with the dive's water: dive.json's environment when it has one,
  // else the rig file's environment or media.
  StereoRig rig;
  // What the water's indices are computed from: dive.json's environment,
  // else the rig file's; none when the rig gives its media as numbers.
  std::optional<RigOptics> optics;
  std::optional<optics::CtdLog> ctd;
  optics::Warnings warnings;  // from the rig and the dive's water

  // `relative` (a path in dive.json) as a path to open.
  std::string path(const std::string& relative) const;

  // The media of frame `index`: the water of the CTD log at the frame's
  // time when the dive has one, else the dive's own water. nullopt when
  // the rig gives its media as numbers (there is nothing to compute).
  std::optional<Media> mediaAt(size_t index, optics::Warnings* warnings) const;

  // The rig of every frame, with that frame's water: one rig for each run
  // of frames whose water's indices stay within kSharedModelIndexTolerance
  // (camera/media_groups.h), so that what is built from a camera once (a
  // table of rays) can be shared along the run. `run_of[k]` numbers frame
  // k's run (0, 1, ...).
  struct FrameRigs {
    std::vector<std::shared_ptr<const StereoRig>> rig_of;
    std::vector<size_t> run_of;
  };
  FrameRigs frameRigs() const;

  // One image of frame `index` (`left` true: the left one) as it is in its
  // file, checked again as at loading (the folder may have changed since):
  // InputError naming the file otherwise.
  cv::Mat readImage(size_t index, bool left) const;
  // ... as 8-bit BGR, as the stages that colour things read it: Bayer
  // raw demosaiced, grey repeated in the three channels, 16 bits scaled to 8.
  cv::Mat3b readColourImage(size_t index, bool left) const;
};

// Loads a dive folder; InputError naming the folder and listing every
// problem (`file: reason`, as `hullmap dive check` prints them) if it has any.
LoadedDive loadDive(const std::string& folder);

// The rig with `media` in front of both cameras.
StereoRig withMedia(const StereoRig& rig, const Media& media);

}  // namespace hullmap
