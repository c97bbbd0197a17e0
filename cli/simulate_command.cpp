// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <memory>

#include "commands.h"
#include "core/error.h"
#include "number_checks.h"
#include "simulator/jerlov_water.h"
#include "simulator/simulate.h"

namespace hullmap::cli {

void addSimulateCommand(CLI::App& app) {
  struct Options {
    SimulationOptions simulation;
    int frames = 0;
    double standoff_m = 0;
    std::string encoding = "rgb";
    std::string fouling = "normal";
    double exposure_ms = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "simulate",
      "simulate a dive along a ship's hull with the default rig (or --rig): refractive per-channel images, "
      "ground truth (poses, depth maps, the hull mesh with its Level of Fouling), as a dive folder. "
      "Presets: tiny (3 frames, for tests), demo (a 1.5 m x 1.2 m patch round a sea chest, about 130 "
      "frames), survey (20 m of side and bilge, thousands of frames), calibration (checkerboard "
      "or ChArUco images in air and under water with the true board poses).\n\n"
      "Example:\n  hullmap simulate --preset demo --out demo-dive\n"
      "  hullmap simulate --preset demo --fouling none --out clean-hull-dive\n"
      "  hullmap simulate --preset demo --standoff-wander-m 0.2 --out near-and-far-dive\n"
      "  hullmap simulate --preset demo --frames 10 --rig tilted-port-rig.json --out tilted-port-dive\n"
      "  hullmap simulate --preset tiny --encoding bayer_rggb --bit-depth 16 --exposure-ms 4 --out raw-dive\n"
      "  hullmap simulate --preset calibration --board charuco --out calibration-set");
  command->add_option("--preset", o->simulation.preset, "which dive")
      ->check(CLI::IsMember(simulationPresets()))
      ->capture_default_str();
  command->add_option("--out", o->simulation.output_folder, "the dive folder to create")->required();
  command->add_option("--frames", o->frames, "at most this many frames")->check(CLI::PositiveNumber);
  command->add_option("--seed", o->simulation.seed, "the fouling and wobble seed")->capture_default_str();
  command->add_option("--standoff-m", o->standoff_m, "camera to hull distance, m (preset: 0.6)")
      ->check(finiteIn(0.1, 3.0, "m"));
  command->add_option("--standoff-wander-m", o->simulation.standoff_wander_m,
                      "the hull presets' stand-off drifts smoothly by up to this, m (0: held; at most half the "
                      "stand-off), so that the hull is seen from several distances")
      ->check(finiteIn(0.0, 1.5, "m"))
      ->capture_default_str();
  command->add_option("--encoding", o->encoding, "rgb, mono, bayer_rggb, bayer_bggr, bayer_grbg or bayer_gbrg")
      ->capture_default_str();
  command->add_option("--bit-depth", o->simulation.bit_depth, "8 or 16 bits per sample")
      ->check(CLI::IsMember({8, 16}))
      ->capture_default_str();
  command->add_option("--water", o->simulation.water_type, "Jerlov water type: I IA IB II III 1C 3C 5C 7C 9C")
      ->check(CLI::IsMember(jerlovWaterTypes()))
      ->capture_default_str();
  command->add_option("--fouling", o->fouling,
                      "the hull's condition: normal (in service: worn, scratched, blistered and rust-stained paint "
                      "under slime and macrofouling) or none (freshly painted: the paint's faint texture alone)")
      ->check(CLI::IsMember(hullConditionNames()))
      ->capture_default_str();
  command->add_option("--rig", o->simulation.rig,
                      "the rig that takes the hull presets' images: 'default' or a rig file that gives an "
                      "environment (its water's indices are computed per channel), e.g. another port or lens")
      ->capture_default_str();
  command->add_option("--board", o->simulation.calibration_board,
                      "the calibration preset's board: checkerboard (9 x 6 inner corners, 4 cm) or charuco "
                      "(10 x 7 squares of 5 cm, 3.75 cm DICT_4X4_50 markers, seen in part near the image corners)")
      ->check(CLI::IsMember({"checkerboard", "charuco"}));
  command->add_option("--exposure-ms", o->exposure_ms, "motion blur: the shutter stays open this long (0: none)")
      ->check(finiteIn(0.0, 100.0, "ms"));
  command->callback([o] {
    const std::optional<ImageEncoding> encoding = imageEncodingFromName(o->encoding);
    if (!encoding) throw InputError("--encoding: unknown encoding '" + o->encoding + "'");
    o->simulation.encoding = *encoding;
    o->simulation.condition = *hullConditionFromName(o->fouling);
    o->simulation.exposure_s = o->exposure_ms / 1000;
    if (o->frames > 0) o->simulation.frames = o->frames;
    if (o->standoff_m > 0) o->simulation.standoff_m = o->standoff_m;
    const SimulationReport report = simulateDive(o->simulation);
    std::printf("%s: %d stereo frames, %.2f s per stereo pair (%.2f s rendering the two images)\n",
                o->simulation.output_folder.c_str(), report.frames, report.seconds_per_stereo_pair,
                report.seconds_rendering_per_stereo_pair);
  });
}

}  // namespace hullmap::cli
