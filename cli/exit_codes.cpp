// SPDX-License-Identifier: GPL-3.0-or-later
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <set>

#include "commands.h"
#include "core/error.h"

namespace hullmap::cli {
namespace {

// What a command prints reaches its reader only when the buffers are
// flushed, and a full disk (`> /dev/full`) or a closed pipe shows only
// there: without this check a million projected points could be lost with
// exit 0. Run once, after every command, so no command can forget it.
void flushStandardOutput() {
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (!flushed || std::ferror(stdout) || !std::cout) {
    throw RuntimeFailure(std::string("standard output: cannot be written") +
                         (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
  }
}

}  // namespace

void printWarnings(const optics::Warnings& warnings) {
  std::set<std::string> printed;
  for (const std::string& warning : warnings) {
    if (printed.insert(warning).second) std::cerr << "hullmap: warning: " << warning << "\n";
  }
}

LoadedRig loadRigAndWarn(const std::string& spec) {
  LoadedRig loaded = loadRigWithOptics(spec);
  printWarnings(loaded.warnings);
  return loaded;
}

int runHullmap(int argc, char** argv) {
  CLI::App app{
      "hullmap: flat-port underwater stereo footage to hull-relative poses, refractive depth, "
      "textured hull models and coverage reports.\n\n"
      "Example:\n  hullmap camera report --rig default\n"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hullmap 0.1.0");
  addCameraCommands(app);
  addRigCommands(app);
  addOpticsCommands(app);
  addDiveCommands(app);
  addSimulateCommand(app);
  addCalibrateCommands(app);
  addStereoCommands(app);
  addSlamCommand(app);
  addFuseCommand(app);
  addPointsCommand(app);
  addMeshCommand(app);
  addRestoreCommand(app);
  addGltfCommand(app);
  addTextureCommand(app);
  addCoverageCommand(app);
  addReviewCommand(app);
  addEvalCommands(app);
  addBenchCommands(app);
  try {
    app.parse(argc, argv);
    flushStandardOutput();
  } catch (const CLI::ParseError& error) {
    // --help and --version are "errors" with exit code 0 in CLI11.
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  } catch (const InputError& error) {
    std::cerr << "hullmap: error: " << error.what() << "\n";
    return 2;
  } catch (const RuntimeFailure& error) {
    std::cerr << "hullmap: failed: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "hullmap: failed: " << error.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace hullmap::cli
