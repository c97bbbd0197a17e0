// SPDX-License-Identifier: GPL-3.0-or-later
//
// `hullmap bench mesh`: hullmap's fusion and meshing beside the tool a
// user would reach for instead, Open3D's screened Poisson reconstruction
// (Debian's python3-open3d), on the same depth maps and poses, in one run:
// (a) hullmap: fuse, then mesh;
// (b) Open3D on every depth point: the depth maps placed in the world by
//     hullmap's exact back projection (`hullmap points`: Open3D knows no
//     refraction, and a pinhole back projection would misplace them),
//     voxel-downsampled, statistical outliers removed, normals estimated
//     and turned towards the cameras, Poisson, trimmed at a density quantile;
// (c) Open3D's Poisson (same depth and trim) on hullmap's fused cloud.
// Every step runs as a process of its own, so that each has its own time
// and peak memory; every mesh is measured by `eval mesh` against the same
// ground truth and evaluation region. Open3D's TSDF integration is left
// out: it takes pinhole depth images, which a refractive depth map is not.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "bench_mesh.h"
#include "child_process.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "number_checks.h"

namespace hullmap::cli {
namespace {

namespace fs = std::filesystem;

struct BenchMeshOptions {
  std::string dive, depth, poses, out;
  std::string open3d_script = HULLMAP_PEERS_DIR "/open3d_poisson.py";
  int stride = 2;
  int poisson_depth = 10;
  double trim_quantile = 0.05;
};

// One step of one method: a child process whose standard output (a JSON
// summary) goes to `name`.json in the method's folder.
struct Step {
  std::vector<std::string> argv;
  std::string summary;
};

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json value;
  try {
    in >> value;
  } catch (const nlohmann::json::exception&) {
    throw RuntimeFailure(path + ": not the JSON summary expected");
  }
  return value;
}

// The figures of `eval mesh` a table compares, cropped and uncropped.
nlohmann::json figuresOf(const nlohmann::json& evaluation) {
  nlohmann::json figures;
  for (const char* key : {"accuracy_mean_m", "accuracy_median_m", "completeness_mean_m", "precision_1mm",
                          "recall_1mm", "f_score_1mm", "precision_2mm", "recall_2mm", "f_score_2mm", "precision_5mm",
                          "recall_5mm", "f_score_5mm"}) {
    if (evaluation.contains(key)) figures[key] = evaluation[key];
  }
  if (evaluation.contains("uncropped")) {
    for (const char* key : {"f_score_1mm", "f_score_2mm", "f_score_5mm"}) {
      figures["uncropped_" + std::string(key)] = evaluation["uncropped"][key];
    }
  }
  return figures;
}

void runMeshBenchmark(const BenchMeshOptions& o) {
  if (fs::exists(o.out)) throw InputError(o.out + ": exists (the benchmark writes a new folder)");
  const fs::path dive(o.dive);
  for (const fs::path& needed : {dive / "ground_truth" / "hull_mesh.ply", dive / "ground_truth" / "depth", dive / "rig.json",
                                 fs::path(o.open3d_script)}) {
    if (!fs::exists(needed)) throw InputError(needed.string() + ": missing (a simulated dive and the Open3D peer script are needed)");
  }
  const std::string hullmap = fs::read_symlink("/proc/self/exe").string();
  const std::string python = "/usr/bin/python3";  // Debian's, with python3-open3d
  const fs::path out(o.out);
  fs::create_directories(out);
  const std::string points = (out / "depth_points.ply").string();
  const std::string cloud = (out / "hullmap" / "cloud.ply").string();
  // Each method writes its mesh into a folder of its own, as mesh.ply.
  struct Method {
    std::string name;
    std::vector<Step> steps;
  };
  const auto meshOf = [&out](const std::string& method) { return (out / method / "mesh.ply").string(); };
  const std::string depth = std::to_string(o.poisson_depth), trim = std::to_string(o.trim_quantile);
  const std::vector<Method> methods = {
      {"hullmap",
       {{{hullmap, "fuse", o.dive, "--depth", o.depth, "--poses", o.poses, "--out", cloud}, "fuse"},
        {{hullmap, "mesh", cloud, "--out", meshOf("hullmap")}, "mesh"}}},
      {"open3d_poisson_depth_points",
       {{{hullmap, "points", o.dive, "--depth", o.depth, "--poses", o.poses, "--out", points, "--stride",
          std::to_string(o.stride)},
         "points"},
        {{python, o.open3d_script, "--cloud", points, "--out", meshOf("open3d_poisson_depth_points"), "--voxel-m",
          "0.001", "--outlier-neighbours", "16", "--estimate-normals", "--depth", depth, "--trim-quantile", trim},
         "poisson"}}},
      {"open3d_poisson_hullmap_cloud",
       {{{python, o.open3d_script, "--cloud", cloud, "--out", meshOf("open3d_poisson_hullmap_cloud"), "--depth", depth,
          "--trim-quantile", trim},
         "poisson"}}}};

  nlohmann::json table = nlohmann::json::array();
  for (const Method& method : methods) {
    const fs::path folder = out / method.name;
    fs::create_directories(folder);
    nlohmann::json entry = {{"method", method.name}};
    double seconds = 0, peak = 0;
    for (const Step& step : method.steps) {
      std::cerr << "bench mesh: " << method.name << ": " << step.summary << std::endl;
      const std::string summary = (folder / (step.summary + ".json")).string();
      const ChildRun run = runChild(step.argv, summary);
      if (run.exit_code != 0) {
        throw RuntimeFailure(method.name + ": " + step.summary + " failed (exit " + std::to_string(run.exit_code) + ")");
      }
      seconds += run.seconds;
      peak = std::max(peak, run.peak_memory_gb);
      entry["seconds_" + step.summary] = run.seconds;
      entry["peak_memory_gb_" + step.summary] = run.peak_memory_gb;
    }
    entry["seconds"] = seconds;
    entry["peak_memory_gb"] = peak;
    std::cerr << "bench mesh: " << method.name << ": eval mesh" << std::endl;
    const std::string evaluation = (folder / "eval.json").string();
    const ChildRun eval = runChild({hullmap, "eval", "mesh", "--gt", (dive / "ground_truth" / "hull_mesh.ply").string(),
                                    "--est", meshOf(method.name), "--seen-by", (dive / "ground_truth" / "depth").string(),
                                    "--poses", o.poses, "--rig", (dive / "rig.json").string(), "--error-map",
                                    (folder / "errors.png").string()},
                                   evaluation);
    if (eval.exit_code != 0) throw RuntimeFailure(method.name + ": eval mesh failed");
    entry["figures"] = figuresOf(readJson(evaluation));
    table.push_back(entry);
  }
  const nlohmann::json report = {{"dive", o.dive}, {"depth", o.depth}, {"poses", o.poses},
                                 {"stride", o.stride}, {"poisson_depth", o.poisson_depth},
                                 {"trim_quantile", o.trim_quantile}, {"methods", table}};
  writeFileAtomically((out / "bench_mesh.json").string(), report.dump(2) + "\n", ExistingFile::kKeep);
  std::cout << report.dump(2) << std::endl;
}

}  // namespace

void addBenchMeshCommand(CLI::App& bench) {
  auto o = std::make_shared<BenchMeshOptions>();
  CLI::App* command = bench.add_subcommand(
      "mesh",
      "hullmap's fusion and meshing beside Open3D's screened Poisson reconstruction, on the same depth maps "
      "and poses, in one run: (a) hullmap fuse and mesh; (b) Open3D on every --stride-th depth pixel, placed "
      "by hullmap's exact back projection (hullmap points), voxel-downsampled to 1 mm, outliers removed, "
      "normals estimated and turned towards the cameras, Poisson at --poisson-depth, trimmed at the "
      "--trim-quantile of its densities; (c) Open3D's Poisson on hullmap's fused cloud. Each step a process "
      "of its own, with its time and peak memory; each mesh measured by eval mesh against the simulator's "
      "true hull (cropped to what two true depth maps see, and uncropped). Writes every output and "
      "bench_mesh.json into --out and prints it.\n\n"
      "Example:\n  hullmap bench mesh --dive demo-dive --depth demo-dive/stereo/depth "
      "--poses demo-dive/ground_truth/poses.tum --out bench-mesh");
  command->add_option("--dive", o->dive, "a simulated dive (with ground_truth/)")->required()->check(CLI::ExistingDirectory);
  command->add_option("--depth", o->depth, "its depth maps (hullmap stereo's --out)")->required()->check(CLI::ExistingDirectory);
  command->add_option("--poses", o->poses, "TUM trajectory of the left camera")->required()->check(CLI::ExistingFile);
  command->add_option("--out", o->out, "a new folder for the outputs")->required();
  command->add_option("--stride", o->stride, "(b): every this many depth pixels in each direction")
      ->capture_default_str()
      ->check(finiteIn(1, 64));
  command->add_option("--poisson-depth", o->poisson_depth, "(b), (c): Open3D's octree depth")
      ->capture_default_str()
      ->check(finiteIn(6, 13));
  command->add_option("--trim-quantile", o->trim_quantile, "(b), (c): vertices below this quantile of density removed")
      ->capture_default_str()
      ->check(finiteIn(0, 0.5));
  command->add_option("--open3d-script", o->open3d_script, "the Open3D peer (run by /usr/bin/python3)")
      ->capture_default_str();
  command->callback([o] { runMeshBenchmark(*o); });
}

}  // namespace hullmap::cli
