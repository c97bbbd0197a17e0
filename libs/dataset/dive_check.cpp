// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/dive_check.h"

#include <filesystem>
#include <map>

#include "core/error.h"
#include "dataset/dive.h"
#include "dataset/image_file.h"
#include "optics/ctd_log.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

// Whether `relative` names something inside `folder`, also after
// following symbolic links.
bool staysInside(const fs::path& folder, const std::string& relative) {
  const fs::path path(relative);
  if (path.is_absolute()) return false;
  const fs::path normal = path.lexically_normal();
  if (!normal.empty() && *normal.begin() == "..") return false;
  std::error_code error;
  const fs::path root = fs::weakly_canonical(folder, error);
  const fs::path target = fs::weakly_canonical(folder / path, error);
  if (error) return false;
  const auto mismatch = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
  return mismatch.first == root.end();
}

class ProblemList {
 public:
  void add(const std::string& file, const std::string& reason) { problems_.push_back({file, reason}); }
  std::vector<DiveProblem> take() { return std::move(problems_); }

 private:
  std::vector<DiveProblem> problems_;
};

}  // namespace

std::vector<std::string> frameImageProblems(const ImageFileInfo& info, const Dive& dive,
                                            const RefractiveCamera* camera) {
  std::vector<std::string> problems;
  if (camera && (info.width != camera->imageSize().width || info.height != camera->imageSize().height)) {
    problems.push_back("is " + std::to_string(info.width) + "x" + std::to_string(info.height) + ", the rig's camera " +
                       std::to_string(camera->imageSize().width) + "x" + std::to_string(camera->imageSize().height));
  }
  if (info.channels != channelsOf(dive.encoding)) {
    problems.push_back("has " + std::to_string(info.channels) + " channels, encoding " +
                       imageEncodingName(dive.encoding) + " has " + std::to_string(channelsOf(dive.encoding)));
  }
  if (info.bit_depth != dive.bit_depth) {
    problems.push_back("is " + std::to_string(info.bit_depth) + " bit, dive.json says " + std::to_string(dive.bit_depth));
  }
  return problems;
}

std::vector<DiveProblem> checkDive(const std::string& folder) {
  ProblemList problems;
  const fs::path root(folder);
  const std::string dive_path = (root / kDiveFileName).string();
  Dive dive;
  try {
    dive = readDive(folder);
  } catch (const InputError& error) {
    problems.add(dive_path, error.what());
    return problems.take();
  }
  auto inside = [&](const std::string& relative) {
    if (staysInside(root, relative)) return true;
    problems.add(dive_path, "'" + relative + "' escapes the dive folder");
    return false;
  };

  // The rig: its camera sizes are what the images must have, and its
  // environment (unless the dive has its own) gives the water.
  std::optional<StereoRig> rig;
  std::optional<RigOptics> rig_optics = dive.optics;
  if (dive.rig == "default" || inside(dive.rig)) {
    try {
      LoadedRig loaded = loadRigWithOptics(dive.rig == "default" ? "default" : (root / dive.rig).string());
      rig = std::move(loaded.rig);
      if (!rig_optics) rig_optics = loaded.optics;
    } catch (const InputError& error) {
      problems.add((root / dive.rig).string(), error.what());
    }
  }
  std::optional<optics::CtdLog> ctd;
  if (!dive.ctd_log.empty() && inside(dive.ctd_log)) {
    try {
      ctd = optics::CtdLog::read((root / dive.ctd_log).string());
    } catch (const InputError& error) {
      problems.add((root / dive.ctd_log).string(), error.what());
    }
  }
  // The water must be computable at every frame, not only parse.
  if (rig_optics) {
    auto evaluate = [&](const optics::Environment& environment, const std::string& where) {
      try {
        optics::mediaFromEnvironment(environment, rig_optics->wavelengths_nm, nullptr);
      } catch (const InputError& error) {
        problems.add(where, error.what());
      }
    };
    evaluate(rig_optics->environment, dive.optics ? dive_path : (root / dive.rig).string());
    if (ctd) {
      for (const StereoFrame& frame : dive.frames) {
        if (frame.timestamp_s < ctd->startS() || frame.timestamp_s > ctd->endS()) continue;
        optics::Environment environment = rig_optics->environment;
        environment.water = ctd->at(frame.timestamp_s, environment.water);
        evaluate(environment, (root / dive.ctd_log).string() + " at " + std::to_string(frame.timestamp_s) + " s");
      }
    }
  } else if (rig && ctd) {
    problems.add((root / dive.ctd_log).string(),
                 "a CTD log needs an environment to compute the water's indices from (in dive.json or the rig "
                 "file); the rig gives its media as numbers");
  }
  for (const std::string* navigation : {&dive.navigation.depth_csv, &dive.navigation.dvl_csv, &dive.navigation.poses_tum}) {
    if (navigation->empty() || !inside(*navigation)) continue;
    if (!fs::is_regular_file(root / *navigation)) problems.add((root / *navigation).string(), "missing");
  }

  std::map<std::string, size_t> first_use;  // image path -> frame index
  for (size_t i = 0; i < dive.frames.size(); ++i) {
    const StereoFrame& frame = dive.frames[i];
    const std::string frame_name = dive_path + ": frames[" + std::to_string(i) + "]";
    if (i > 0 && !(frame.timestamp_s > dive.frames[i - 1].timestamp_s)) {
      problems.add(frame_name, frame.timestamp_s == dive.frames[i - 1].timestamp_s
                                   ? "duplicate timestamp " + std::to_string(frame.timestamp_s) + " s"
                                   : "timestamp goes back in time");
    }
    if (ctd && (frame.timestamp_s < ctd->startS() || frame.timestamp_s > ctd->endS())) {
      problems.add(frame_name, "timestamp lies outside the CTD log");
    }
    for (const auto& [image, camera] : {std::pair<const std::string&, const RefractiveCamera*>{frame.left, rig ? &rig->left : nullptr},
                                        {frame.right, rig ? &rig->right : nullptr}}) {
      if (!inside(image)) continue;
      const std::string path = (root / image).string();
      if (const auto [used, is_new] = first_use.emplace(image, i); !is_new) {
        problems.add(path, "also used by frame " + std::to_string(used->second));
        continue;
      }
      std::string problem;
      const std::optional<ImageFileInfo> info = inspectImageFile(path, &problem);
      if (!info) {
        problems.add(path, problem);
        continue;
      }
      for (const std::string& problem : frameImageProblems(*info, dive, camera)) problems.add(path, problem);
    }
  }
  if (dive.frames.empty()) problems.add(dive_path, "no frames");
  return problems.take();
}

}  // namespace hullmap
