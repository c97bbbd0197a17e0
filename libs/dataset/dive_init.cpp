// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/dive_init.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/staging_folder.h"
#include "core/error.h"
#include "dataset/image_file.h"
#include "optics/ctd_log.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

std::optional<double> numberIn(const std::string& text) { return parseDecimal(text); }

struct Pair {
  fs::path left, right;
  std::optional<double> name_time;  // the names' shared timestamp, when they are numbers
};

// Pairs by identical file stems; failing that, by numeric stems within 1 ms.
std::vector<Pair> pairImages(const std::vector<fs::path>& left, const std::vector<fs::path>& right,
                             std::vector<std::string>* unmatched) {
  std::map<std::string, fs::path> right_by_stem;
  for (const fs::path& path : right) right_by_stem[path.stem().string()] = path;
  std::vector<Pair> pairs;
  std::map<std::string, bool> right_used;
  for (const fs::path& path : left) {
    const auto match = right_by_stem.find(path.stem().string());
    if (match == right_by_stem.end()) continue;
    pairs.push_back({path, match->second, numberIn(path.stem().string())});
    right_used[match->first] = true;
  }
  if (pairs.empty()) {
    std::vector<std::pair<double, fs::path>> right_times;
    for (const fs::path& path : right) {
      if (const auto time = numberIn(path.stem().string())) right_times.emplace_back(*time, path);
    }
    for (const fs::path& path : left) {
      const auto time = numberIn(path.stem().string());
      if (!time) continue;
      const auto nearest = std::min_element(right_times.begin(), right_times.end(), [&](const auto& a, const auto& b) {
        return std::abs(a.first - *time) < std::abs(b.first - *time);
      });
      if (nearest == right_times.end() || std::abs(nearest->first - *time) > 1e-3) continue;
      if (right_used[nearest->second.stem().string()]) continue;
      pairs.push_back({path, nearest->second, *time});
      right_used[nearest->second.stem().string()] = true;
    }
  }
  std::map<std::string, bool> left_used;
  for (const Pair& pair : pairs) left_used[pair.left.string()] = true;
  for (const fs::path& path : left) {
    if (!left_used[path.string()]) unmatched->push_back(path.string());
  }
  for (const fs::path& path : right) {
    if (!right_used[path.stem().string()]) unmatched->push_back(path.string());
  }
  return pairs;
}

std::map<std::string, double> readTimestamps(const std::string& path) {
  std::istringstream in(readFile(path));
  std::map<std::string, double> times;
  std::string line;
  bool header = true;
  for (int number = 1; std::getline(in, line); ++number) {
    if (isBlankOrComment(line)) continue;
    const std::vector<std::string> fields = splitCsvLine(line);
    if (header) {
      if (fields != std::vector<std::string>{"name", "timestamp_s"}) {
        throw InputError(path + ": line " + std::to_string(number) + ": the header must be name,timestamp_s");
      }
      header = false;
      continue;
    }
    const std::optional<double> time = fields.size() == 2 ? parseDecimal(fields[1]) : std::nullopt;
    if (!time) throw InputError(path + ": line " + std::to_string(number) + ": expected name,timestamp_s");
    times[fs::path(fields[0]).stem().string()] = *time;
  }
  return times;
}

// Hard links keep a dive of thousands of frames free; across file systems, a copy.
// A symbolic link is followed first: linking the link itself would leave a
// dangling relative link inside the dive.
void linkOrCopy(const fs::path& link_or_file, const fs::path& to) {
  std::error_code error;
  const fs::path from = fs::canonical(link_or_file);
  fs::create_hard_link(from, to, error);
  if (!error) return;
  fs::copy_file(from, to, error);
  if (error) throw InputError(from.string() + ": cannot be copied into the dive: " + error.message());
}

}  // namespace

DiveInitReport initDive(const DiveInitOptions& options) {
  if (options.fps && !(*options.fps > 0)) throw InputError("--fps must be positive");
  if (options.fps && !options.timestamps_csv.empty()) throw InputError("give --timestamps or --fps, not both");

  DiveInitReport report;
  const std::vector<Pair> pairs =
      pairImages(listImageFiles(options.left_folder), listImageFiles(options.right_folder), &report.unmatched);
  if (pairs.empty()) throw InputError("no image in " + options.left_folder + " has a partner in " + options.right_folder);
  const std::map<std::string, double> csv_times =
      options.timestamps_csv.empty() ? std::map<std::string, double>() : readTimestamps(options.timestamps_csv);

  Dive& dive = report.dive;
  std::string problem;
  const std::optional<ImageFileInfo> first = inspectImageFile(pairs.front().left.string(), &problem);
  if (!first) throw InputError(pairs.front().left.string() + ": " + problem);
  dive.bit_depth = first->bit_depth;
  dive.encoding = options.bayer ? *options.bayer : first->channels == 1 ? ImageEncoding::kMono : ImageEncoding::kRgb;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Pair& pair = pairs[i];
    double time;
    if (options.fps) {
      time = i / *options.fps;
    } else if (!csv_times.empty()) {
      const auto found = csv_times.find(pair.left.stem().string());
      if (found == csv_times.end()) throw InputError(options.timestamps_csv + ": no timestamp for " + pair.left.string());
      time = found->second;
    } else if (pair.name_time) {
      time = *pair.name_time;
    } else {
      throw InputError(pair.left.string() + ": its name is no timestamp; give --timestamps or --fps");
    }
    dive.frames.push_back({time, "left/" + frameFileStem(i) + pair.left.extension().string(),
                           "right/" + frameFileStem(i) + pair.right.extension().string()});
  }
  std::sort(dive.frames.begin(), dive.frames.end(),
            [](const StereoFrame& a, const StereoFrame& b) { return a.timestamp_s < b.timestamp_s; });
  for (size_t i = 1; i < dive.frames.size(); ++i) {
    if (!(dive.frames[i].timestamp_s > dive.frames[i - 1].timestamp_s)) {
      throw InputError("two frames share the timestamp " + std::to_string(dive.frames[i].timestamp_s) +
                       " s (" + dive.frames[i - 1].left + ", " + dive.frames[i].left + ")");
    }
  }

  // Assembled beside the destination and renamed at the end: all or nothing.
  StagingFolder staging(options.output_folder);
  const fs::path& root = staging.path();
  try {
    fs::create_directories(root / "left");
    fs::create_directories(root / "right");
    for (size_t i = 0; i < pairs.size(); ++i) {
      linkOrCopy(pairs[i].left, root / "left" / (frameFileStem(i) + pairs[i].left.extension().string()));
      linkOrCopy(pairs[i].right, root / "right" / (frameFileStem(i) + pairs[i].right.extension().string()));
    }
    if (options.rig != "default") {
      loadRig(options.rig);  // refuse a broken rig now, not at the first stage
      fs::copy_file(options.rig, root / "rig.json");
      dive.rig = "rig.json";
    }
    if (!options.ctd_log.empty()) {
      optics::CtdLog::read(options.ctd_log);  // likewise
      fs::copy_file(options.ctd_log, root / "ctd.csv");
      dive.ctd_log = "ctd.csv";
    }
    writeFileAtomically((root / kDiveFileName).string(), diveToJson(dive));
  } catch (const fs::filesystem_error& failure) {
    throw InputError(options.output_folder + ": cannot build the dive: " + failure.what());
  }
  staging.commit();
  return report;
}

}  // namespace hullmap
