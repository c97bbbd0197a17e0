// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "camera_report.h"
#include "commands.h"
#include "core/error.h"
#include "number_checks.h"
#include "rig/rig_file.h"

namespace hullmap::cli {
namespace {

struct CameraSelection {
  std::string rig = "default";
  std::string camera = "left";
  std::string channel = "green";
};

void addSelectionOptions(CLI::App& command, CameraSelection& selection) {
  command.add_option("--rig", selection.rig, "rig file (JSON, see README) or 'default'")
      ->capture_default_str();
  command.add_option("--camera", selection.camera, "which camera of the rig")
      ->check(CLI::IsMember({"left", "right"}))
      ->capture_default_str();
  command.add_option("--channel", selection.channel, "colour channel (its own wavelength)")
      ->check(CLI::IsMember({"red", "green", "blue"}))
      ->capture_default_str();
}

// Reads all of standard input as lines of three numbers. Everything is
// checked before anything is printed, so a bad line leaves no partial output.
std::vector<Eigen::Vector3d> readTriples(std::istream& in, const char* what) {
  std::vector<Eigen::Vector3d> triples;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    std::istringstream fields(line);
    std::string token[4];
    int count = 0;
    while (count < 4 && fields >> token[count]) ++count;
    Eigen::Vector3d triple;
    bool ok = count == 3;
    for (int i = 0; ok && i < 3; ++i) {
      char* end = nullptr;
      triple[i] = std::strtod(token[i].c_str(), &end);
      ok = end != token[i].c_str() && *end == '\0' && std::isfinite(triple[i]);
    }
    if (!ok) {
      throw InputError("standard input, line " + std::to_string(number) + ": expected '" + what +
                       "' (three finite numbers), got '" + line + "'");
    }
    triples.push_back(triple);
  }
  return triples;
}

// printf into a string of whatever length the numbers need.
template <typename... Numbers>
std::string formatLine(const char* format, Numbers... numbers) {
  std::string text(std::snprintf(nullptr, 0, format, numbers...), '\0');
  std::snprintf(text.data(), text.size() + 1, format, numbers...);
  return text;
}

const RefractiveCamera& selectCamera(const StereoRig& rig, const std::string& name) {
  return name == "left" ? rig.left : rig.right;
}

void runProject(const CameraSelection& selection) {
  const StereoRig rig = loadRigAndWarn(selection.rig).rig;
  const RefractiveCamera& camera = selectCamera(rig, selection.camera);
  const Channel channel = *channelFromName(selection.channel);
  std::string output;
  for (const Eigen::Vector3d& point : readTriples(std::cin, "x y z")) {
    const std::optional<Eigen::Vector2d> pixel = camera.project(point, channel);
    output += pixel ? formatLine("%.9f %.9f\n", pixel->x(), pixel->y()) : "invalid\n";
  }
  std::cout << output << std::flush;
}

void runBackproject(const CameraSelection& selection) {
  const StereoRig rig = loadRigAndWarn(selection.rig).rig;
  const RefractiveCamera& camera = selectCamera(rig, selection.camera);
  const Channel channel = *channelFromName(selection.channel);
  std::string output;
  for (const Eigen::Vector3d& input : readTriples(std::cin, "u v z")) {
    std::optional<Eigen::Vector3d> point;
    if (const std::optional<Ray> ray = camera.backproject(input.head<2>(), channel)) {
      point = ray->pointAtZ(input.z());
    }
    output += point ? formatLine("%.12f %.12f %.12f\n", point->x(), point->y(), point->z())
                    : "invalid\n";
  }
  std::cout << output << std::flush;
}

}  // namespace

void addCameraCommands(CLI::App& app) {
  CLI::App* camera = app.add_subcommand("camera", "the refractive camera model of a rig");
  camera->require_subcommand(1);

  auto project_selection = std::make_shared<CameraSelection>();
  CLI::App* project = camera->add_subcommand(
      "project",
      "project 3D points in water (camera frame, metres) to pixels.\n"
      "Reads lines 'x y z' on standard input and prints 'u v' (9 decimals) or 'invalid'.\n\n"
      "Example:\n  echo '0.1 0.05 0.8' | hullmap camera project --rig default --camera left");
  addSelectionOptions(*project, *project_selection);
  project->callback([project_selection] { runProject(*project_selection); });

  auto back_selection = std::make_shared<CameraSelection>();
  CLI::App* backproject = camera->add_subcommand(
      "backproject",
      "back-project pixels to 3D points in water.\n"
      "Reads lines 'u v z' and prints the point 'x y z' of the pixel's ray in water whose "
      "camera-frame z is the given one, or 'invalid'.\n\n"
      "Example:\n  echo '100 200 0.5' | hullmap camera backproject --rig default --camera right");
  addSelectionOptions(*backproject, *back_selection);
  backproject->callback([back_selection] { runBackproject(*back_selection); });

  auto report_options = std::make_shared<CameraReportOptions>();
  CLI::App* report = camera->add_subcommand(
      "report",
      "report a rig: fields of view in air and in water, and how far the refractive model's "
      "pixels lie from a pinhole's at several distances across the image.\n\n"
      "Example:\n  hullmap camera report --rig default --json report.json --heat-maps .");
  report->add_option("--rig", report_options->rig, "rig file (JSON) or 'default'")
      ->capture_default_str();
  report->add_option("--channel", report_options->channel, "colour channel")
      ->check(CLI::IsMember({"red", "green", "blue"}))
      ->capture_default_str();
  report->add_option("--fit-distance-m", report_options->fit_distance_m,
                     "distance at which the in-water pinhole is fitted")
      ->check(finiteIn(0.05, 100, "m"))
      ->capture_default_str();
  report->add_option("--json", report_options->json_path,
                     "also write the report as JSON to this file");
  report->add_option("--heat-maps", report_options->heat_map_dir,
                     "also write PNG heat maps of the pixel shift into this folder")
      ->check(CLI::ExistingDirectory);
  report->add_flag("--force", report_options->force, "replace the JSON and heat maps where they exist");
  report->callback([report_options] { runCameraReport(*report_options); });
}

}  // namespace hullmap::cli
