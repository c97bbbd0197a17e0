// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <memory>

#include "commands.h"
#include "core/error.h"
#include "dataset/dive_check.h"
#include "dataset/dive_init.h"
#include "number_checks.h"

namespace hullmap::cli {
namespace {

void addInitCommand(CLI::App& dive_app) {
  struct Options {
    DiveInitOptions init;
    std::string bayer;
    double fps = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = dive_app.add_subcommand(
      "init",
      "build a dive folder from a left and a right image folder: pairs by file name (or by "
      "timestamps in the names), timestamps from a CSV (name,timestamp_s), a frame rate or the "
      "names; unmatched images are listed.\n\n"
      "Example:\n  hullmap dive init --left cam0 --right cam1 --rig rig.json --fps 10 --out dive");
  command->add_option("--left", o->init.left_folder, "left camera's images")->required()->check(CLI::ExistingDirectory);
  command->add_option("--right", o->init.right_folder, "right camera's images")->required()->check(CLI::ExistingDirectory);
  command->add_option("--rig", o->init.rig, "rig file, or 'default'")->capture_default_str();
  command->add_option("--ctd", o->init.ctd_log, "CTD log (CSV)")->check(CLI::ExistingFile);
  command->add_option("--timestamps", o->init.timestamps_csv, "timestamps CSV: name,timestamp_s")
      ->check(CLI::ExistingFile);
  command->add_option("--fps", o->fps, "frame rate, when neither names nor a CSV give timestamps")
      ->check(finitePositive(100000, "Hz"));
  command->add_option("--bayer", o->bayer, "the Bayer pattern of raw images")
      ->check(CLI::IsMember({"rggb", "bggr", "grbg", "gbrg"}));
  command->add_option("--out", o->init.output_folder, "the dive folder to create")->required();
  command->callback([o] {
    if (o->fps > 0) o->init.fps = o->fps;
    if (!o->bayer.empty()) o->init.bayer = imageEncodingFromName("bayer_" + o->bayer);
    const DiveInitReport report = initDive(o->init);
    std::printf("%s: %zu stereo frames, %s %d bit\n", o->init.output_folder.c_str(),
                report.dive.frames.size(), imageEncodingName(report.dive.encoding).c_str(),
                report.dive.bit_depth);
    for (const std::string& image : report.unmatched) std::printf("  unmatched: %s\n", image.c_str());
  });
}

void addCheckCommand(CLI::App& dive_app) {
  auto folder = std::make_shared<std::string>();
  CLI::App* command = dive_app.add_subcommand(
      "check",
      "validate a dive folder without changing it: prints every problem (file and reason) and "
      "exits with 2 if there is any.\n\n"
      "Example:\n  hullmap dive check dive");
  command->add_option("folder", *folder, "the dive folder")->required();
  command->callback([folder] {
    const std::vector<DiveProblem> problems = checkDive(*folder);
    for (const DiveProblem& problem : problems) {
      std::printf("%s: %s\n", problem.file.c_str(), problem.reason.c_str());
    }
    if (!problems.empty()) {
      throw InputError(*folder + ": " + std::to_string(problems.size()) + " problem" +
                       (problems.size() > 1 ? "s" : ""));
    }
    std::printf("%s: no problems\n", folder->c_str());
  });
}

}  // namespace

void addDiveCommands(CLI::App& app) {
  CLI::App* dive_app = app.add_subcommand("dive", "dive folders: build and check");
  dive_app->require_subcommand(1);
  addInitCommand(*dive_app);
  addCheckCommand(*dive_app);
}

}  // namespace hullmap::cli
