// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <CLI/CLI.hpp>

#include "dataset/dive.h"
#include "rig/rig_file.h"

namespace hullmap::cli {

// Each adds its subcommand group to the program.
void addCameraCommands(CLI::App& app);
void addRigCommands(CLI::App& app);
void addBenchCommands(CLI::App& app);
void addOpticsCommands(CLI::App& app);
void addDiveCommands(CLI::App& app);
void addSimulateCommand(CLI::App& app);
void addCalibrateCommands(CLI::App& app);
void addStereoCommands(CLI::App& app);
void addEvalCommands(CLI::App& app);
void addFuseCommand(CLI::App& app);
void addPointsCommand(CLI::App& app);
void addMeshCommand(CLI::App& app);
void addRestoreCommand(CLI::App& app);
void addGltfCommand(CLI::App& app);
void addTextureCommand(CLI::App& app);
void addCoverageCommand(CLI::App& app);
void addReviewCommand(CLI::App& app);
void addSlamCommand(CLI::App& app);
// `eval mesh` and `eval texture`, under `eval`.
void addEvalMeshCommand(CLI::App& eval);
void addEvalTextureCommand(CLI::App& eval);
void addEvalPosesCommand(CLI::App& eval);
void addEvalCoverageCommand(CLI::App& eval);

// Loads a rig (file or "default") and prints its warnings (a formula used
// outside its range of validity, say) to standard error.
hullmap::LoadedRig loadRigAndWarn(const std::string& spec);

// Each distinct warning once, on standard error.
void printWarnings(const optics::Warnings& warnings);

// Runs the program on argv; returns the exit code (0 ok, 1 runtime failure,
// 2 usage or bad input). Errors go to standard error.
int runHullmap(int argc, char** argv);

}  // namespace hullmap::cli
