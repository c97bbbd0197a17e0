// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/dive.h"

#include <algorithm>
#include <cmath>

#include "core/atomic_file.h"
#include "core/json_field.h"
#include "rig/optics_json.h"

namespace hullmap {
namespace {

constexpr const char* kFormat = "hullmap-dive/1";

struct EncodingName {
  ImageEncoding encoding;
  const char* name;
};
constexpr EncodingName kEncodings[] = {
    {ImageEncoding::kRgb, "rgb"},          {ImageEncoding::kMono, "mono"},
    {ImageEncoding::kBayerRggb, "bayer_rggb"}, {ImageEncoding::kBayerBggr, "bayer_bggr"},
    {ImageEncoding::kBayerGrbg, "bayer_grbg"}, {ImageEncoding::kBayerGbrg, "bayer_gbrg"},
};

// A timestamp as dive.json keeps it: to the nanosecond, the precision of
// the TUM trajectories beside a dive (written %.9f). A time summed frame by
// frame (0.1 + 0.1 + 0.1 is 0.30000000000000004, whose shortest exact form
// that is) is then written 0.3, and reads back as the same number as the
// trajectory's time of that frame. No camera clock resolves a nanosecond.
double toNanoseconds(double time_s) { return std::round(time_s * 1e9) / 1e9; }

std::string optionalPath(const JsonField& parent, const char* key) {
  return parent.has(key) ? parent.child(key).string() : std::string();
}

}  // namespace

std::string imageEncodingName(ImageEncoding encoding) {
  for (const EncodingName& entry : kEncodings) {
    if (entry.encoding == encoding) return entry.name;
  }
  return "?";
}

std::optional<ImageEncoding> imageEncodingFromName(const std::string& name) {
  for (const EncodingName& entry : kEncodings) {
    if (name == entry.name) return entry.encoding;
  }
  return std::nullopt;
}

std::string frameFileStem(size_t index) {
  const std::string number = std::to_string(index);
  return std::string(6 - std::min<size_t>(6, number.size()), '0') + number;
}

int channelsOf(ImageEncoding encoding) { return encoding == ImageEncoding::kRgb ? 3 : 1; }

Dive parseDiveJson(const std::string& text, const std::string& source_name) {
  const nlohmann::json document = parseJsonStrictly(text, source_name);
  const JsonField root(document, "", source_name);
  root.expectObject({"format", "description", "rig", "environment", "wavelengths_nm", "ctd_log",
                     "images", "frames", "navigation"});
  const std::string format = root.required("format").string();
  if (format != kFormat) {
    root.child("format").fail(std::string("must be \"") + kFormat + "\", got \"" + format + "\"");
  }
  Dive dive;
  dive.rig = root.required("rig").string();
  if (root.has("environment")) dive.optics = readOptics(root);
  else if (root.has("wavelengths_nm")) root.child("wavelengths_nm").fail("only an environment is evaluated at wavelengths");
  dive.ctd_log = optionalPath(root, "ctd_log");

  const JsonField images = root.required("images");
  images.expectObject({"encoding", "bit_depth"});
  const std::string encoding = images.required("encoding").string();
  const std::optional<ImageEncoding> parsed = imageEncodingFromName(encoding);
  if (!parsed) {
    images.child("encoding").fail("must be rgb, mono, bayer_rggb, bayer_bggr, bayer_grbg or bayer_gbrg, got \"" + encoding + "\"");
  }
  dive.encoding = *parsed;
  const double bit_depth = images.required("bit_depth").number();
  if (bit_depth != 8 && bit_depth != 16) images.child("bit_depth").fail("must be 8 or 16");
  dive.bit_depth = static_cast<int>(bit_depth);

  const JsonField frames = root.required("frames");
  if (!frames.value().is_array()) frames.fail("must be an array");
  for (size_t i = 0; i < frames.value().size(); ++i) {
    const JsonField frame(frames.value()[i], frames.path() + "[" + std::to_string(i) + "]", source_name);
    frame.expectObject({"timestamp_s", "left", "right"});
    dive.frames.push_back({frame.required("timestamp_s").number(), frame.required("left").string(),
                           frame.required("right").string()});
  }
  if (root.has("navigation")) {
    const JsonField navigation = root.child("navigation");
    navigation.expectObject({"depth_csv", "dvl_csv", "poses_tum"});
    dive.navigation = {optionalPath(navigation, "depth_csv"), optionalPath(navigation, "dvl_csv"),
                       optionalPath(navigation, "poses_tum")};
  }
  return dive;
}

Dive readDive(const std::string& folder) {
  const std::string path = folder + "/" + kDiveFileName;
  return parseDiveJson(readFile(path), path);
}

std::string diveToJson(const Dive& dive) {
  nlohmann::json document{{"format", kFormat},
                          {"rig", dive.rig},
                          {"images", {{"encoding", imageEncodingName(dive.encoding)}, {"bit_depth", dive.bit_depth}}},
                          {"frames", nlohmann::json::array()}};
  if (dive.optics) {
    writeOptics(*dive.optics, document);
  }
  if (!dive.ctd_log.empty()) document["ctd_log"] = dive.ctd_log;
  for (const StereoFrame& frame : dive.frames) {
    document["frames"].push_back({{"timestamp_s", toNanoseconds(frame.timestamp_s)}, {"left", frame.left}, {"right", frame.right}});
  }
  nlohmann::json navigation = nlohmann::json::object();
  if (!dive.navigation.depth_csv.empty()) navigation["depth_csv"] = dive.navigation.depth_csv;
  if (!dive.navigation.dvl_csv.empty()) navigation["dvl_csv"] = dive.navigation.dvl_csv;
  if (!dive.navigation.poses_tum.empty()) navigation["poses_tum"] = dive.navigation.poses_tum;
  if (!navigation.empty()) document["navigation"] = navigation;
  return document.dump(2) + "\n";
}

}  // namespace hullmap
