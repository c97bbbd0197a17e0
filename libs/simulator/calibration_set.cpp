// SPDX-License-Identifier: GPL-3.0-or-later
//
// The `calibration` preset: what a flat-port rig's calibration session
// records, with the truth beside it, so that both calibration steps can be
// tested against known answers. A flat-port rig is calibrated in two
// stages: the bare lenses in air first (intrinsics, distortion and the
// stereo extrinsics, with no refraction to confuse them), then the ports
// under water (their normal, distance and thickness, the lenses held
// fixed). So the set holds a checkerboard seen by the default rig twice:
// air/ with the rig's lenses in air, and water/ with the same rig in its
// housing in a clear tank, each with the true left_camera_from_board
// poses in ground_truth/, plus the true rig.json and the board's board.json.
#include "simulator/calibration_set.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/staging_folder.h"
#include "dataset/dive.h"
#include "dataset/image_file.h"
#include "dataset/trajectory.h"
#include "rig/default_rig.h"
#include "simulator/calibration_board.h"
#include "simulator/image_encoding.h"
#include "simulator/jerlov_water.h"
#include "simulator/procedural_noise.h"
#include "simulator/renderer.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

constexpr int kDefaultPairs = 40;

// The rig as it is calibrated in air: the same lenses and ports, but with
// every index the air's, so that rays cross the port unbent: the bare lens.
StereoRig inAir(const StereoRig& rig) {
  auto bare = [](const RefractiveCamera& camera) {
    Media media = camera.media();
    for (Channel channel : kAllChannels) {
      const double air = media[channel].air;
      media[channel] = RefractiveIndices{air, air, air};
    }
    return RefractiveCamera(camera.lens(), camera.port(), media);
  };
  return StereoRig{bare(rig.left), bare(rig.right), rig.right_from_left};
}

// The light power at which the board's brightest white reaches 0.9: the
// camera's automatic exposure, so that a board at 0.4 m does not clip and
// one at 1.6 m is not lost in the noise. The brightness of a white point is
// the renderer's with a uniform light (renderer.cpp): incidence, inverse
// square, the lens' cos^4; the water's little attenuation is left out,
// which only errs on the dark side. Sampled on a grid over the board
// with its margin.
double exposedLightPower(const BoardGeometry& board, const RigidTransform& camera_from_board,
                         const RefractiveCamera& camera) {
  constexpr int kGrid = 7;
  const Eigen::Vector3d normal = camera_from_board.rotation * Eigen::Vector3d::UnitZ();
  double brightest = 0;
  for (int a = 0; a < kGrid; ++a) {
    for (int b = 0; b < kGrid; ++b) {
      const Eigen::Vector3d on_board((-2 + (board.inner_columns + 3) * a / (kGrid - 1.0)) * board.square_m,
                                     (-2 + (board.inner_rows + 3) * b / (kGrid - 1.0)) * board.square_m, 0);
      const Eigen::Vector3d point = camera_from_board * on_board;
      const std::optional<Eigen::Vector2d> pixel = camera.projectToImagePlane(point, Channel::kGreen);
      if (!pixel) continue;
      const std::optional<Eigen::Vector3d> in_air = camera.lens().backprojectToDirection(*pixel);
      if (!in_air) continue;
      const double distance = point.norm();
      const double cos_air = in_air->z();
      brightest = std::max(brightest, BoardScene::kWhiteAlbedo * std::abs(normal.dot(point)) /
                                          (distance * distance * distance) * std::pow(cos_air, 4));
    }
  }
  if (!(brightest > 0)) throw RuntimeFailure("the calibration board is not in view");
  return 0.9 / brightest;
}

// The preset's boards. The checkerboard: 9 x 6 inner corners, 4 cm
// squares. The ChArUco board: 10 x 7 squares of 5 cm (9 x 6 inner
// corners), markers of 3.75 cm from the 4 x 4 dictionary, whose large
// bits (6 across a marker with its border) are still 2.7 px wide at 1 m in air.
BoardGeometry presetBoard(const std::string& kind) {
  if (kind == "checkerboard") return BoardGeometry{};
  if (kind == "charuco") return parseBoardSpec("charuco:10x7", 0.05, 0.0375, "DICT_4X4_50");
  throw InputError("--board '" + kind + "': the calibration preset draws a checkerboard or a charuco board");
}

struct Medium {
  const char* name;
  StereoRig rig;
  WaterOptics water;
  std::vector<RigidTransform> left_from_board;
};

}  // namespace

SimulationReport simulateCalibrationSet(const SimulationOptions& options) {
  if (options.frames && *options.frames < 1) throw InputError("--frames must be at least 1");
  if (options.standoff_m) throw InputError("--standoff-m does not apply to the calibration preset");
  if (options.standoff_wander_m != 0) throw InputError("--standoff-wander-m does not apply to the calibration preset");
  if (options.exposure_s > 0) throw InputError("--exposure-ms does not apply to the calibration preset");
  const int pairs = options.frames ? std::min(*options.frames, kDefaultPairs) : kDefaultPairs;
  const BoardGeometry board = presetBoard(options.calibration_board.value_or("checkerboard"));
  const StereoRig rig = defaultRig();
  const StereoRig air_rig = inAir(rig);
  // Each medium its own poses, as two sessions would have.
  std::vector<Medium> media;
  media.push_back({"air", air_rig, WaterOptics{}, drawBoardPoses(board, air_rig, pairs, mix64(options.seed * 2))});
  // A calibration tank of filtered water: the clearest of Jerlov's types.
  const WaterOptics tank = jerlovWater("I", defaultRigOptics().wavelengths_nm);
  media.push_back({"water", rig, tank, drawBoardPoses(board, rig, pairs, mix64(options.seed * 2 + 1))});

  RenderSettings render;
  // 16 rays a pixel: 256 moved the corners cornerSubPix finds by 0.03 px RMS at most.
  render.samples_per_axis = 4;
  render.beam_exponent = 0;  // lit evenly, as a calibration is, so that the image corners stay bright
  render.noise_sigma = 0.005;  // a clean sensor's; the dive's 0.01 is for murkier work

  StagingFolder staging_folder(options.output_folder);  // all or nothing
  const fs::path& staging = staging_folder.path();
  SimulationReport report;
  try {
    writeRigFile(rig, (staging / "rig.json").string(), defaultRigOptics());
    nlohmann::json board_json{{"format", "hullmap-board/1"},
                              {"type", board.kind == BoardKind::kCharuco ? "charuco" : "checkerboard"},
                              {"board", boardSpec(board)},
                              {"inner_columns", board.inner_columns},
                              {"inner_rows", board.inner_rows},
                              {"square_m", board.square_m}};
    if (board.kind == BoardKind::kCharuco) {
      board_json["marker_m"] = board.marker_m;
      board_json["dictionary"] = board.dictionary;
    }
    writeFileAtomically((staging / "board.json").string(), board_json.dump(2) + "\n");
    fs::create_directories(staging / "ground_truth");
    Progress progress("simulate calibration", 2L * pairs);
    const auto start = std::chrono::steady_clock::now();
    double rendering_seconds = 0;
    for (size_t m = 0; m < media.size(); ++m) {
      const Medium& medium = media[m];
      const fs::path folder = staging / medium.name;
      for (const char* side : {"left", "right"}) fs::create_directories(folder / side);
      // The left camera is the world: the right one sits at left_from_right.
      const Exposure left = Exposure::still(RigidTransform{});
      const Exposure right = Exposure::still(medium.rig.right_from_left.inverse());
      std::vector<StampedPose> poses;
      for (int i = 0; i < pairs; ++i) {
        const RigidTransform& left_from_board = medium.left_from_board[i];
        const BoardScene scene(board, left_from_board);
        // One exposure for the pair, the left camera's, as a synchronised rig takes it.
        render.light_power = exposedLightPower(board, left_from_board, medium.rig.left);
        const std::uint64_t frame_seed = mix64(options.seed ^ mix64(m * 1000003 + i));
        const auto render_start = std::chrono::steady_clock::now();
        const cv::Mat3f left_image = renderImage(scene, medium.water, medium.rig.left, left, render, 2 * frame_seed);
        const cv::Mat3f right_image =
            renderImage(scene, medium.water, medium.rig.right, right, render, 2 * frame_seed + 1);
        rendering_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
        const std::string file = frameFileStem(i) + ".png";
        writeImageFile(folder / "left" / file, encodeImage(left_image, options.encoding, options.bit_depth));
        writeImageFile(folder / "right" / file, encodeImage(right_image, options.encoding, options.bit_depth));
        poses.push_back({static_cast<double>(i), left_from_board});
        progress.advance();
      }
      // In TUM's terms the left camera is the world and the board the moving "camera".
      writeFileAtomically((staging / "ground_truth" / ("board_poses_" + std::string(medium.name) + ".tum")).string(),
                          "# left_camera_from_board of each image pair, the timestamp its index\n" +
                              trajectoryToTum(poses));
    }
    progress.finish();
    report.frames = 2 * pairs;  // the stereo pairs written, in air and under water
    report.seconds_per_stereo_pair =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / (2.0 * pairs);
    report.seconds_rendering_per_stereo_pair = rendering_seconds / (2.0 * pairs);
  } catch (const fs::filesystem_error& failure) {
    throw InputError(options.output_folder + ": cannot write the calibration set: " + failure.what());
  }
  staging_folder.commit();
  return report;
}

}  // namespace hullmap
