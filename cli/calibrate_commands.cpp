// SPDX-License-Identifier: GPL-3.0-or-later
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "calibration/air_calibration.h"
#include "calibration/perspective_comparison.h"
#include "calibration/port_calibration.h"
#include "calibration/wavelength_calibration.h"
#include "calibration_report.h"
#include "commands.h"
#include "core/error.h"
#include "core/staging_folder.h"
#include "number_checks.h"
#include "optics/environment.h"

namespace hullmap::cli {
namespace {

using nlohmann::json;

// The board, as both commands take it.
struct BoardOptions {
  std::string spec = "checkerboard:9x6";
  double square_m = 0;
  double marker_m = 0;     // ChArUco
  std::string dictionary;  // ChArUco

  BoardGeometry geometry() const { return parseBoardSpec(spec, square_m, marker_m, dictionary); }
  json toJson() const {
    json board{{"spec", spec}, {"square_m", square_m}};
    if (marker_m > 0) board["marker_m"] = marker_m;
    if (!dictionary.empty()) board["dictionary"] = dictionary;
    return board;
  }
};

void addBoardOptions(CLI::App* command, BoardOptions* board) {
  command->add_option("--board", board->spec,
                      "checkerboard:COLUMNSxROWS (inner corners) or charuco:COLUMNSxROWS (squares)")
      ->capture_default_str();
  command->add_option("--square-m", board->square_m, "side of a square in metres")
      ->required()
      ->check(finitePositive(10, "m"));
  command->add_option("--marker-m", board->marker_m, "ChArUco: side of a marker in metres")
      ->check(finitePositive(10, "m"));
  command->add_option("--dictionary", board->dictionary, "ChArUco: OpenCV's ArUco dictionary, e.g. DICT_4X4_50");
}

struct AirOptions {
  std::string left_folder, right_folder;
  BoardOptions board;
  std::string output_path;
  std::string report_folder;  // default: beside the rig file
  std::string template_rig = "default";
  bool rational = false;
};

bool exists(const std::string& path) {
  struct stat status;
  return stat(path.c_str(), &status) == 0;
}

// Checked before any work; the writes refuse to replace as well.
void refuseExistingOutputs(const std::string& rig_path, const std::string& report_folder) {
  if (exists(rig_path)) throw InputError(rig_path + ": already exists; choose a new rig file");
  if (exists(report_folder)) throw InputError(report_folder + ": already exists; choose a new report folder (--report)");
}

// The boards of one camera's folder, with every skipped image and the count
// told on standard error.
BoardDetections detectAndTell(const char* command, const std::string& folder, const char* camera,
                              const BoardGeometry& board, const std::optional<ImageSize>& expected_size) {
  std::fprintf(stderr, "%s: finding the board in %s (%s)\n", command, folder.c_str(), camera);
  BoardDetections detections = detectBoards(folder, board, expected_size);
  for (const SkippedImage& image : detections.skipped) {
    std::fprintf(stderr, "%s: skipped %s: %s\n", command, image.image.c_str(), image.reason.c_str());
  }
  std::fprintf(stderr, "%s: board found in %d of %zu images\n", command, detections.found(), detections.views.size());
  return detections;
}

// --report, or by default NAME-report beside the rig file NAME.json.
std::string reportFolder(const std::string& given, const std::string& rig_path) {
  if (!given.empty()) return given;
  std::filesystem::path path(rig_path);
  return (path.parent_path() / (path.stem().string() + "-report")).string();
}

json lensJson(const LensCalibration& lens, int images_with_board) {
  const Intrinsics& k = lens.lens.intrinsics();
  const Intrinsics& sigma = lens.intrinsics_sigma;
  const char* names[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
  json distortion, distortion_sigma;
  for (int i = 0; i < 8; ++i) {
    distortion[names[i]] = lens.lens.distortion().coefficients[i];
    distortion_sigma[names[i]] = lens.distortion_sigma[i];
  }
  int outliers = 0;
  for (const ViewResidual& view : lens.residuals) outliers += view.outlier;
  return {{"images_with_board", images_with_board},
          {"images_used", images_with_board - outliers},
          {"rms_px", lens.rms_px},
          {"intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}},
          {"intrinsics_sigma", {{"fx", sigma.fx}, {"fy", sigma.fy}, {"cx", sigma.cx}, {"cy", sigma.cy}}},
          {"distortion", distortion},
          {"distortion_sigma", distortion_sigma}};
}

json residualsJson(const std::vector<ViewResidual>& residuals) {
  json list = json::array();
  for (const ViewResidual& view : residuals) {
    list.push_back({{"image", view.image}, {"rms_px", view.rms_px}, {"outlier", view.outlier}});
  }
  return list;
}

json skippedJson(const std::vector<SkippedImage>& skipped) {
  json list = json::array();
  for (const SkippedImage& image : skipped) list.push_back({{"image", image.image}, {"reason", image.reason}});
  return list;
}

// The report folder and the rig file appear together: the folder is
// committed first, and removed again (it is ours, just made) if the rig
// file cannot be written.
void commitWithRig(StagingFolder& staging, const std::string& report_folder, const std::function<void()>& writeRig) {
  staging.commit();
  try {
    writeRig();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove_all(report_folder, ignored);
    throw;
  }
}

std::vector<BoardView> foundViews(const BoardDetections& detections) {
  std::vector<BoardView> views;
  for (const std::optional<BoardView>& view : detections.views) {
    if (view) views.push_back(*view);
  }
  return views;
}

void printLens(const char* name, const LensCalibration& lens) {
  const Intrinsics& k = lens.lens.intrinsics();
  const Intrinsics& s = lens.intrinsics_sigma;
  int outliers = 0;
  for (const ViewResidual& view : lens.residuals) outliers += view.outlier;
  std::printf("%s: fx %.3f +- %.3f, fy %.3f +- %.3f, cx %.3f +- %.3f, cy %.3f +- %.3f px; RMS %.3f px over %zu images",
              name, k.fx, s.fx, k.fy, s.fy, k.cx, s.cx, k.cy, s.cy, lens.rms_px, lens.residuals.size() - outliers);
  std::printf(outliers ? ", %d outlier images left out\n" : "\n", outliers);
}

void runAir(const AirOptions& options) {
  const BoardGeometry board = options.board.geometry();
  const std::string report_folder = reportFolder(options.report_folder, options.output_path);
  refuseExistingOutputs(options.output_path, report_folder);
  const LoadedRig template_rig = loadRigAndWarn(options.template_rig);
  AirCalibrationOptions calibration;
  calibration.rational = options.rational;

  const BoardDetections left = detectAndTell("calibrate air", options.left_folder, "left", board, std::nullopt);
  std::optional<BoardDetections> right;
  if (!options.right_folder.empty()) {
    right = detectAndTell("calibrate air", options.right_folder, "right", board, std::nullopt);
  }

  StereoRig rig = template_rig.rig;
  json report{{"format", "hullmap-calibration-report/1"},
              {"kind", "air"},
              {"board", options.board.toJson()},
              {"template_rig", options.template_rig}};
  json section{{"air", {{"board", options.board.toJson()}}}};
  std::vector<BoardView> left_views = foundViews(left), right_views;
  if (right) {
    right_views = foundViews(*right);
    const StereoAirCalibration stereo = calibrateStereoInAir(left.views, right->views, board, calibration);
    rig.left = RefractiveCamera(stereo.left.lens, rig.left.port(), rig.left.media());
    rig.right = RefractiveCamera(stereo.right.lens, rig.right.port(), rig.right.media());
    rig.right_from_left = stereo.right_from_left;
    section["air"]["left"] = lensJson(stereo.left, left.found());
    section["air"]["right"] = lensJson(stereo.right, right->found());
    int pair_outliers = 0;
    for (const ViewResidual& pair : stereo.pairs) pair_outliers += pair.outlier;
    section["air"]["stereo"] = {{"pairs_used", static_cast<int>(stereo.pairs.size()) - pair_outliers},
                                {"rms_px", stereo.rms_px},
                                {"baseline_m", stereo.right_from_left.translation.norm()},
                                {"baseline_sigma_m", stereo.baseline_sigma_m},
                                {"translation_m", {stereo.right_from_left.translation.x(),
                                                   stereo.right_from_left.translation.y(),
                                                   stereo.right_from_left.translation.z()}},
                                {"translation_sigma_m", {stereo.translation_sigma_m.x(), stereo.translation_sigma_m.y(),
                                                         stereo.translation_sigma_m.z()}},
                                {"rotation_sigma_deg", {stereo.rotation_sigma_rad.x() * 180 / M_PI,
                                                        stereo.rotation_sigma_rad.y() * 180 / M_PI,
                                                        stereo.rotation_sigma_rad.z() * 180 / M_PI}},
                                {"sigma_method", "covariance of the joint refinement of both lenses, the rig and "
                                                 "every board pose"}};
    report["left"] = {{"residuals", residualsJson(stereo.left.residuals)}, {"skipped", skippedJson(left.skipped)}};
    report["right"] = {{"residuals", residualsJson(stereo.right.residuals)}, {"skipped", skippedJson(right->skipped)}};
    report["stereo_pairs"] = residualsJson(stereo.pairs);
    printLens("left", stereo.left);
    printLens("right", stereo.right);
    std::printf("stereo: baseline %.3f +- %.3f mm, RMS %.3f px over %d pairs\n", rig.baselineM() * 1000,
                stereo.baseline_sigma_m * 1000, stereo.rms_px, static_cast<int>(stereo.pairs.size()) - pair_outliers);
  } else {
    const LensCalibration lens = calibrateLensInAir(left_views, board, calibration);
    rig.left = RefractiveCamera(lens.lens, rig.left.port(), rig.left.media());
    section["air"]["left"] = lensJson(lens, left.found());
    section["air"]["right"] = "from the template rig (no --right images)";
    report["left"] = {{"residuals", residualsJson(lens.residuals)}, {"skipped", skippedJson(left.skipped)}};
    printLens("left", lens);
    std::printf("right: kept from %s (give --right to calibrate it and the baseline)\n", options.template_rig.c_str());
  }
  report["calibration"] = section["air"];

  // The report folder appears whole, and only with the rig beside it.
  StagingFolder staging(report_folder);
  const double left_coverage = writeCornerCoveragePng((staging.path() / "coverage_left.png").string(), left_views,
                                                      rig.left.imageSize(), "left", ExistingFile::kKeep);
  report["corner_coverage"]["left"] = left_coverage;
  if (right) {
    report["corner_coverage"]["right"] = writeCornerCoveragePng(
        (staging.path() / "coverage_right.png").string(), right_views, rig.right.imageSize(), "right", ExistingFile::kKeep);
  }
  section["air"]["corner_coverage"] = report["corner_coverage"];
  writeFileAtomically((staging.path() / "report.json").string(), report.dump(2) + "\n", ExistingFile::kKeep);
  commitWithRig(staging, report_folder,
                [&] { writeRigFile(rig, options.output_path, template_rig.optics, ExistingFile::kKeep, section.dump()); });
  std::printf("%s: written (ports and media from %s); report in %s\n", options.output_path.c_str(),
              options.template_rig.c_str(), report_folder.c_str());
}

struct PortOptions {
  std::string rig;
  std::string left_folder, right_folder;
  BoardOptions board;
  std::string output_path;
  std::string report_folder;
  bool shared_port = false;
  bool estimate_thickness = false;
  bool wavelengths = false;
};

json intrinsicsJson(const Intrinsics& k, const Intrinsics& sigma) {
  return {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
          {"sigma", {{"fx", sigma.fx}, {"fy", sigma.fy}, {"cx", sigma.cx}, {"cy", sigma.cy}}}};
}

json portJson(const PortEstimate& estimate, bool thickness_estimated) {
  const FlatPort& port = estimate.port;
  json result{{"normal", {port.normal.x(), port.normal.y(), port.normal.z()}},
              {"tilt_deg", estimate.tilt_deg},
              {"normal_sigma_deg", estimate.normal_sigma_deg},
              {"distance_m", port.distance_m},
              {"distance_sigma_m", estimate.distance_sigma_m},
              {"thickness_m", port.thickness_m}};
  if (thickness_estimated) {
    result["thickness_sigma_m"] = estimate.thickness_sigma_m;
  } else {
    result["thickness"] = "from the rig file, not estimated";
  }
  return result;
}

void runPort(const PortOptions& options) {
  const BoardGeometry board = options.board.geometry();
  const std::string report_folder = reportFolder(options.report_folder, options.output_path);
  refuseExistingOutputs(options.output_path, report_folder);
  const LoadedRig loaded = loadRigAndWarn(options.rig);
  const StereoRig& rig = loaded.rig;

  const BoardDetections left =
      detectAndTell("calibrate port", options.left_folder, "left", board, rig.left.imageSize());
  const BoardDetections right =
      detectAndTell("calibrate port", options.right_folder, "right", board, rig.right.imageSize());
  PortCalibrationOptions calibration;
  calibration.shared_port = options.shared_port;
  calibration.estimate_thickness = options.estimate_thickness;
  // A rig from `calibrate air` knows how well its lenses are known: they
  // are then refined within that, so that their uncertainty reaches the ports.
  const json air = loaded.calibration_json.empty() ? json() : json::parse(loaded.calibration_json).value("air", json());
  auto inAirSigma = [&](const char* camera) -> std::optional<Intrinsics> {
    if (!air.contains(camera) || !air[camera].is_object() || !air[camera].contains("intrinsics_sigma")) return std::nullopt;
    const json& s = air[camera]["intrinsics_sigma"];
    const Intrinsics sigma{s.value("fx", NAN), s.value("fy", NAN), s.value("cx", NAN), s.value("cy", NAN)};
    for (double value : sigma.asArray()) {
      if (!(std::isfinite(value) && value > 0)) return std::nullopt;
    }
    return sigma;
  };
  calibration.left_intrinsics_sigma = inAirSigma("left");
  calibration.right_intrinsics_sigma = inAirSigma("right");
  const bool lens_prior = calibration.left_intrinsics_sigma && calibration.right_intrinsics_sigma;
  std::fprintf(stderr, "calibrate port: %s\n",
               lens_prior ? "lenses refined within their in-air standard deviations"
                          : "lenses held fixed (the rig has no in-air standard deviations of both lenses)");
  std::fprintf(stderr, "calibrate port: searching the port distance, then refining everything\n");
  const PortCalibration result = calibratePortsUnderWater(rig, left.views, right.views, board, calibration);

  int outliers = 0;
  for (const ViewResidual& pair : result.pairs) outliers += pair.outlier;
  json port_section{{"board", options.board.toJson()},
                    {"model", "exact refractive reprojection error, green channel"},
                    {"lenses", lens_prior ? "refined within their in-air standard deviations" : "held fixed"},
                    {"shared_port", options.shared_port},
                    {"pairs_used", static_cast<int>(result.pairs.size()) - outliers},
                    {"rms_px", result.rms_px},
                    {"left_port", portJson(result.left, options.estimate_thickness)},
                    {"right_port", portJson(result.right, options.estimate_thickness)},
                    {"baseline_m", result.rig.baselineM()},
                    {"baseline_sigma_m", result.baseline_sigma_m},
                    {"translation_sigma_m", {result.translation_sigma_m.x(), result.translation_sigma_m.y(),
                                             result.translation_sigma_m.z()}},
                    {"rotation_sigma_deg", {result.rotation_sigma_rad.x() * 180 / M_PI,
                                            result.rotation_sigma_rad.y() * 180 / M_PI,
                                            result.rotation_sigma_rad.z() * 180 / M_PI}},
                    {"undetermined", result.undetermined},
                    {"left_intrinsics", intrinsicsJson(result.rig.left.lens().intrinsics(), result.left_intrinsics_sigma)},
                    {"right_intrinsics", intrinsicsJson(result.rig.right.lens().intrinsics(), result.right_intrinsics_sigma)},
                    {"sigma_method", "covariance of the joint refinement, scaled by the residual variance"}};
  StereoRig calibrated = result.rig;
  std::optional<RigOptics> optics = loaded.optics;
  if (options.wavelengths) {
    if (!optics) throw InputError(options.rig + ": --wavelengths needs a rig with an environment (its indices then follow the wavelength)");
    std::fprintf(stderr, "calibrate port: finding the board in the red and blue channels\n");
    ChannelViews red, blue;
    red.left = detectBoards(options.left_folder, board, rig.left.imageSize(), Channel::kRed).views;
    red.right = detectBoards(options.right_folder, board, rig.right.imageSize(), Channel::kRed).views;
    blue.left = detectBoards(options.left_folder, board, rig.left.imageSize(), Channel::kBlue).views;
    blue.right = detectBoards(options.right_folder, board, rig.right.imageSize(), Channel::kBlue).views;
    std::vector<std::optional<RigidTransform>> poses(left.views.size());
    for (size_t p = 0; p < result.pairs.size(); ++p) {
      if (!result.pairs[p].outlier) poses[result.pair_index[p]] = result.left_from_board[p];
    }
    const WavelengthCalibration wavelengths = calibrateWavelengths(result.rig, *optics, poses, red, blue, board);
    optics->wavelengths_nm[Channel::kRed] = wavelengths.red.wavelength_nm;
    optics->wavelengths_nm[Channel::kBlue] = wavelengths.blue.wavelength_nm;
    optics::Warnings warnings;
    const Media media = optics::mediaFromEnvironment(optics->environment, optics->wavelengths_nm, &warnings);
    printWarnings(warnings);
    calibrated = StereoRig{RefractiveCamera(calibrated.left.lens(), calibrated.left.port(), media),
                           RefractiveCamera(calibrated.right.lens(), calibrated.right.port(), media),
                           calibrated.right_from_left};
    auto channelJson = [](const WavelengthEstimate& e) {
      return json{{"wavelength_nm", e.wavelength_nm}, {"sigma_nm", e.sigma_nm}, {"rms_px", e.rms_px}, {"corners", e.corners}};
    };
    port_section["wavelengths"] = {{"red", channelJson(wavelengths.red)},
                                   {"green", {{"wavelength_nm", optics->wavelengths_nm[Channel::kGreen]}, {"fixed", true}}},
                                   {"blue", channelJson(wavelengths.blue)}};
    std::printf("dominant wavelengths: red %.1f +- %.1f nm (RMS %.3f px), blue %.1f +- %.1f nm (RMS %.3f px), green %.1f nm (fixed)\n",
                wavelengths.red.wavelength_nm, wavelengths.red.sigma_nm, wavelengths.red.rms_px,
                wavelengths.blue.wavelength_nm, wavelengths.blue.sigma_nm, wavelengths.blue.rms_px,
                optics->wavelengths_nm[Channel::kGreen]);
  }
  json section = loaded.calibration_json.empty() ? json::object() : json::parse(loaded.calibration_json);
  section["port"] = port_section;
  json report{{"format", "hullmap-calibration-report/1"},
              {"kind", "port"},
              {"rig", options.rig},
              {"calibration", port_section},
              {"initial_search", {{"left_distance_m", result.initial_distance_left_m},
                                  {"right_distance_m", result.initial_distance_right_m}}},
              {"pairs", residualsJson(result.pairs)},
              {"skipped", skippedJson(left.skipped)}};
  for (const json& skipped : skippedJson(right.skipped)) report["skipped"].push_back(skipped);

  for (const char* name : {"left", "right"}) {
    const PortEstimate& e = std::string(name) == "left" ? result.left : result.right;
    std::printf("%s port: tilt %.3f +- %.3f degrees, distance %.3f +- %.3f mm, thickness %.3f mm%s\n", name,
                e.tilt_deg, e.normal_sigma_deg, e.port.distance_m * 1000, e.distance_sigma_m * 1000,
                e.port.thickness_m * 1000,
                options.estimate_thickness ? (" +- " + std::to_string(e.thickness_sigma_m * 1000)).c_str() : " (given)");
  }
  std::printf("baseline %.3f +- %.3f mm; RMS %.3f px over %d pairs%s\n", result.rig.baselineM() * 1000,
              result.baseline_sigma_m * 1000, result.rms_px, static_cast<int>(result.pairs.size()) - outliers,
              outliers ? (", " + std::to_string(outliers) + " outlier pairs left out").c_str() : "");
  for (const std::string& problem : result.undetermined) std::printf("not determined by these images: %s\n", problem.c_str());

  StagingFolder staging(report_folder);
  // The perspective approximation on the same images, beside the exact
  // model: a diagnosis, which too few views for a pinhole calibration
  // only leave out.
  report["perspective_approximation"]["model"] =
      "OpenCV pinhole with k1 k2 p1 p2 k3, calibrated on these underwater images";
  for (const bool in_right : {false, true}) {
    const char* name = in_right ? "right" : "left";
    const ImageSize& size = (in_right ? rig.right : rig.left).imageSize();
    const std::string side(name);
    const double refractive =
        writeResidualMapPng((staging.path() / ("residuals_refractive_" + side + ".png")).string(),
                            in_right ? result.right_residuals : result.left_residuals, size, side + ", refractive",
                            ExistingFile::kKeep);
    report["perspective_approximation"]["refractive_" + side + "_rms_px"] = refractive;
    try {
      const PerspectiveFit pinhole = fitPerspectiveToViews(foundViews(in_right ? right : left), board);
      writeResidualMapPng((staging.path() / ("residuals_perspective_" + side + ".png")).string(), pinhole.residuals,
                          size, side + ", perspective approximation", ExistingFile::kKeep);
      report["perspective_approximation"][side + "_rms_px"] = pinhole.rms_px;
      std::printf("%s: perspective approximation on the same images RMS %.3f px (refractive %.3f px)\n", name,
                  pinhole.rms_px, refractive);
    } catch (const InputError& error) {
      report["perspective_approximation"][side + "_rms_px"] = std::string("not fitted: ") + error.what();
    }
  }
  report["corner_coverage"]["left"] = writeCornerCoveragePng(
      (staging.path() / "coverage_left.png").string(), foundViews(left), rig.left.imageSize(), "left", ExistingFile::kKeep);
  report["corner_coverage"]["right"] = writeCornerCoveragePng((staging.path() / "coverage_right.png").string(),
                                                              foundViews(right), rig.right.imageSize(), "right",
                                                              ExistingFile::kKeep);
  writeFileAtomically((staging.path() / "report.json").string(), report.dump(2) + "\n", ExistingFile::kKeep);
  commitWithRig(staging, report_folder, [&] { writeRigFile(calibrated, options.output_path, optics, ExistingFile::kKeep, section.dump()); });
  std::printf("%s: written; report in %s\n", options.output_path.c_str(), report_folder.c_str());
}

}  // namespace

void addCalibrateCommands(CLI::App& app) {
  CLI::App* calibrate = app.add_subcommand("calibrate", "calibrate a rig from images of a checkerboard or ChArUco board");
  calibrate->require_subcommand(1);

  auto options = std::make_shared<AirOptions>();
  CLI::App* air = calibrate->add_subcommand(
      "air",
      "calibrate the bare lenses in air (intrinsics, distortion, and with --right the stereo baseline) with "
      "OpenCV; images without a board are listed and skipped, outlier images left out. Writes a rig file "
      "whose ports and media come from a template rig, with a \"calibration\" section (uncertainties, "
      "residuals), and a report folder (report.json, corner coverage PNGs).\n\n"
      "Example:\n  hullmap calibrate air --left air/left --right air/right --board checkerboard:9x6 "
      "--square-m 0.025 --out air-rig.json\n"
      "  hullmap calibrate air --left air/left --right air/right --board charuco:10x7 --square-m 0.05 "
      "--marker-m 0.0375 --dictionary DICT_4X4_50 --out air-rig.json");
  air->add_option("--left", options->left_folder, "folder of the left camera's images")->required();
  air->add_option("--right", options->right_folder, "folder of the right camera's images, paired by order");
  addBoardOptions(air, &options->board);
  air->add_option("--out", options->output_path, "rig file to write (must not exist)")->required();
  air->add_option("--report", options->report_folder, "report folder to write (default: beside --out, NAME-report)");
  air->add_option("--template", options->template_rig, "rig whose ports and media the new rig takes")
      ->capture_default_str();
  air->add_flag("--rational", options->rational, "also estimate k4 k5 k6 (OpenCV's rational model; wide-angle lenses)");
  air->callback([options] { runAir(*options); });

  auto port = std::make_shared<PortOptions>();
  CLI::App* port_command = calibrate->add_subcommand(
      "port",
      "calibrate the ports under water: each camera's port normal and distance (and with --estimate-thickness "
      "its thickness), the baseline and every board pose, refined together on the exact refractive "
      "reprojection error (green channel) with the lenses of --rig (calibrated in air) held fixed. Needs no "
      "initial guess. Writes a rig file with the estimates and their standard deviations in its "
      "\"calibration\" section, and a report folder; says which parameters the images could not determine.\n\n"
      "Example:\n  hullmap calibrate port --rig air-rig.json --left water/left --right water/right "
      "--board checkerboard:9x6 --square-m 0.04 --out rig.json");
  port_command->add_option("--rig", port->rig, "rig file from `calibrate air` (lenses, thickness, media)")->required();
  port_command->add_option("--left", port->left_folder, "folder of the left camera's underwater images")->required();
  port_command->add_option("--right", port->right_folder, "folder of the right camera's images, paired by order")
      ->required();
  addBoardOptions(port_command, &port->board);
  port_command->add_option("--out", port->output_path, "rig file to write (must not exist)")->required();
  port_command->add_option("--report", port->report_folder, "report folder (default: beside --out, NAME-report)");
  port_command->add_flag("--shared-port", port->shared_port, "both cameras behind one physical window");
  port_command->add_flag("--estimate-thickness", port->estimate_thickness, "estimate the ports' thickness too");
  port_command->add_flag("--wavelengths", port->wavelengths,
                         "estimate the red and blue channels' dominant wavelengths from their corners (green fixed)");
  port_command->callback([port] { runPort(*port); });
}

}  // namespace hullmap::cli
