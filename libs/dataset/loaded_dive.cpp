// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/loaded_dive.h"

#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "camera/media_groups.h"
#include "core/error.h"
#include "dataset/dive_check.h"
#include "dataset/image_file.h"

namespace hullmap {

std::string LoadedDive::path(const std::string& relative) const {
  return (std::filesystem::path(folder) / relative).string();
}

std::optional<Media> LoadedDive::mediaAt(size_t index, optics::Warnings* warnings_out) const {
  if (!optics) return std::nullopt;
  optics::Environment environment = optics->environment;
  if (ctd) environment.water = ctd->at(dive.frames.at(index).timestamp_s, environment.water);
  return optics::mediaFromEnvironment(environment, optics->wavelengths_nm, warnings_out);
}

cv::Mat LoadedDive::readImage(size_t index, bool left) const {
  const StereoFrame& frame = dive.frames.at(index);
  const std::string file = path(left ? frame.left : frame.right);
  cv::Mat image = readImageFileOrThrow(file);
  const std::vector<std::string> problems =
      frameImageProblems(imageInfoOf(image), dive, left ? &rig.left : &rig.right);
  if (!problems.empty()) {
    std::string message = file + ": ";
    for (size_t i = 0; i < problems.size(); ++i) message += (i > 0 ? "; " : "") + problems[i];
    throw InputError(message);
  }
  return image;
}

LoadedDive::FrameRigs LoadedDive::frameRigs() const {
  std::vector<Media> media;
  for (size_t k = 0; k < dive.frames.size(); ++k) {
    const std::optional<Media> water = mediaAt(k, nullptr);
    media.push_back(water ? *water : rig.left.media());
  }
  FrameRigs rigs;
  rigs.rig_of.resize(media.size());
  rigs.run_of.resize(media.size());
  const std::vector<std::vector<size_t>> runs = groupByWater(media, kSharedModelIndexTolerance);
  for (size_t run = 0; run < runs.size(); ++run) {
    auto shared = std::make_shared<const StereoRig>(optics ? withMedia(rig, media[runs[run].front()]) : rig);
    for (const size_t k : runs[run]) {
      rigs.rig_of[k] = shared;
      rigs.run_of[k] = run;
    }
  }
  return rigs;
}

cv::Mat3b LoadedDive::readColourImage(size_t index, bool left) const {
  cv::Mat raw = readImage(index, left);
  if (raw.depth() == CV_16U) raw.convertTo(raw, CV_8U, 1.0 / 257);
  cv::Mat3b colour;
  switch (dive.encoding) {
    case ImageEncoding::kRgb: colour = raw; break;
    case ImageEncoding::kMono: cv::cvtColor(raw, colour, cv::COLOR_GRAY2BGR); break;
    case ImageEncoding::kBayerRggb: cv::cvtColor(raw, colour, cv::COLOR_BayerRGGB2BGR); break;
    case ImageEncoding::kBayerBggr: cv::cvtColor(raw, colour, cv::COLOR_BayerBGGR2BGR); break;
    case ImageEncoding::kBayerGrbg: cv::cvtColor(raw, colour, cv::COLOR_BayerGRBG2BGR); break;
    case ImageEncoding::kBayerGbrg: cv::cvtColor(raw, colour, cv::COLOR_BayerGBRG2BGR); break;
  }
  return colour;
}

LoadedDive loadDive(const std::string& folder) {
  const std::vector<DiveProblem> problems = checkDive(folder);
  if (!problems.empty()) {
    std::string message = folder + ": not a sound dive, " + std::to_string(problems.size()) + " problem" +
                          (problems.size() > 1 ? "s" : "") + " (as `hullmap dive check` finds them):";
    for (const DiveProblem& problem : problems) message += "\n  " + problem.file + ": " + problem.reason;
    throw InputError(message);
  }
  const std::filesystem::path root(folder);
  Dive dive = readDive(folder);
  LoadedRig loaded = loadRigWithOptics(dive.rig == "default" ? "default" : (root / dive.rig).string());
  StereoRig rig = loaded.rig;
  std::optional<RigOptics> optics = loaded.optics;
  optics::Warnings warnings = loaded.warnings;
  if (dive.optics) {
    // The dive's own water replaces the rig file's, warnings and all.
    optics = dive.optics;
    warnings.clear();
    rig = withMedia(rig, optics::mediaFromEnvironment(optics->environment, optics->wavelengths_nm, &warnings));
  }
  std::optional<optics::CtdLog> ctd;
  if (!dive.ctd_log.empty()) ctd = optics::CtdLog::read((root / dive.ctd_log).string());
  return LoadedDive{folder, std::move(dive), std::move(rig), std::move(optics), std::move(ctd), std::move(warnings)};
}

StereoRig withMedia(const StereoRig& rig, const Media& media) {
  return StereoRig{RefractiveCamera(rig.left.lens(), rig.left.port(), media),
                   RefractiveCamera(rig.right.lens(), rig.right.port(), media), rig.right_from_left};
}

}  // namespace hullmap
