// SPDX-License-Identifier: GPL-3.0-or-later
#include "rig/rig_file.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/json_field.h"
#include "core/error.h"
#include "rig/default_rig.h"
#include "rig/optics_json.h"

namespace hullmap {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "hullmap-rig/1";

// An index given once for all channels, or per channel.
PerChannel<double> readIndex(const JsonField& field) {
  if (field.value().is_number()) return PerChannel<double>::uniform(field.number());
  field.expectObject({"red", "green", "blue"});
  PerChannel<double> result;
  for (Channel channel : kAllChannels) result[channel] = field.required(channelName(channel)).number();
  return result;
}

Media readMedia(const JsonField& field) {
  field.expectObject({"air", "port", "water"});
  const PerChannel<double> air = readIndex(field.required("air"));
  const PerChannel<double> port = readIndex(field.required("port"));
  const PerChannel<double> water = readIndex(field.required("water"));
  Media media;
  for (Channel channel : kAllChannels) {
    media[channel] = RefractiveIndices{air[channel], port[channel], water[channel]};
    if (const std::string problem = media[channel].problem(); !problem.empty()) {
      field.fail(std::string(channelName(channel)) + " channel: " + problem);
    }
  }
  return media;
}

// Computes the media, naming the rig file in any range error.
Media mediaOf(const RigOptics& rig_optics, const JsonField& root, optics::Warnings* warnings) {
  try {
    return optics::mediaFromEnvironment(rig_optics.environment, rig_optics.wavelengths_nm, warnings);
  } catch (const InputError& error) {
    root.child("environment").fail(error.what());
  }
}

FlatPort readPort(const JsonField& field) {
  field.expectObject({"normal", "distance_m", "thickness_m", "diameter_m"});
  FlatPort port;
  const std::vector<double> normal = field.required("normal").numbers(3);
  port.normal = Eigen::Vector3d(normal[0], normal[1], normal[2]);
  const double length = port.normal.norm();
  if (length == 0) field.child("normal").fail("must not be the zero vector");
  if (std::abs(length - 1.0) > 1e-6) {
    field.child("normal").fail("must be a unit vector, its length is " + std::to_string(length));
  }
  port.normal /= length;  // exactly unit, after the check above
  port.distance_m = field.required("distance_m").positive();
  port.thickness_m = field.required("thickness_m").positive();
  port.diameter_m = field.required("diameter_m").positive();
  if (const std::string problem = port.problem(); !problem.empty()) field.fail(problem);
  return port;
}

Distortion readDistortion(const JsonField& field) {
  field.expectObject({"model", "k1", "k2", "k3", "k4", "k5", "k6", "p1", "p2"});
  const std::string model = field.required("model").string();
  Distortion distortion;
  auto coefficient = [&field](const char* key) {
    return field.has(key) ? field.child(key).number() : 0.0;
  };
  if (model == "none") {
    for (const char* key : {"k1", "k2", "k3", "k4", "k5", "k6", "p1", "p2"}) {
      if (field.has(key)) field.child(key).fail("not a coefficient of model \"none\"");
    }
    distortion.model = DistortionModel::kNone;
  } else if (model == "opencv") {
    distortion.model = DistortionModel::kOpenCv;
    const char* keys[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
    for (int i = 0; i < 8; ++i) distortion.coefficients[i] = coefficient(keys[i]);
  } else if (model == "fisheye") {
    for (const char* key : {"k5", "k6", "p1", "p2"}) {
      if (field.has(key)) field.child(key).fail("not a coefficient of model \"fisheye\"");
    }
    distortion.model = DistortionModel::kFisheye;
    const char* keys[4] = {"k1", "k2", "k3", "k4"};
    for (int i = 0; i < 4; ++i) distortion.coefficients[i] = coefficient(keys[i]);
  } else {
    field.child("model").fail("must be \"none\", \"opencv\" or \"fisheye\", got \"" + model + "\"");
  }
  return distortion;
}

RigidTransform readTransform(const JsonField& field) {
  field.expectObject({"rotation_wxyz", "translation_m"});
  const std::vector<double> q = field.required("rotation_wxyz").numbers(4);
  const std::vector<double> t = field.required("translation_m").numbers(3);
  Eigen::Quaterniond rotation(q[0], q[1], q[2], q[3]);
  const double length = rotation.norm();
  if (std::abs(length - 1.0) > 1e-6) {
    field.child("rotation_wxyz").fail("must be a unit quaternion, its length is " +
                                      std::to_string(length));
  }
  rotation.normalize();
  // A camera more than 100 m from the rig's origin is a unit mistake (or a
  // typo), and 1e308 would make the baseline infinite.
  constexpr double kFarthestM = 100;
  for (double component : t) {
    if (std::abs(component) > kFarthestM) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", component);
      field.child("translation_m").fail("must lie within 100 m of the rig's origin, got " + std::string(value) + " m");
    }
  }
  return RigidTransform{rotation, Eigen::Vector3d(t[0], t[1], t[2])};
}

// The shared port plane, given in the rig frame, seen from one camera.
FlatPort portInCamera(const FlatPort& in_rig, const RigidTransform& rig_from_camera,
                      const JsonField& field) {
  FlatPort port = in_rig;
  port.normal = rig_from_camera.rotation.conjugate() * in_rig.normal;
  port.distance_m = in_rig.distance_m - in_rig.normal.dot(rig_from_camera.translation);
  if (const std::string problem = port.problem(); !problem.empty()) {
    field.fail("the shared port seen from this camera: " + problem);
  }
  return port;
}

struct CameraEntry {
  RefractiveCamera camera;
  RigidTransform rig_from_camera;
};

CameraEntry readCamera(const JsonField& field, const Media& rig_media, const FlatPort* shared_port) {
  field.expectObject({"image_size", "intrinsics", "distortion", "port", "media", "rig_from_camera"});
  // A camera may look through other media than the rig's (its own housing).
  const Media media = field.has("media") ? readMedia(field.child("media")) : rig_media;
  const std::vector<double> size = field.required("image_size").numbers(2);
  for (int i = 0; i < 2; ++i) {
    if (!(size[i] >= 1 && size[i] <= 100000 && size[i] == std::floor(size[i]))) {
      field.child("image_size").fail("must be two whole numbers of pixels, each at least 1");
    }
  }
  const JsonField intrinsics_field = field.required("intrinsics");
  intrinsics_field.expectObject({"fx", "fy", "cx", "cy"});
  const Intrinsics intrinsics{intrinsics_field.required("fx").positive(),
                              intrinsics_field.required("fy").positive(),
                              intrinsics_field.required("cx").number(),
                              intrinsics_field.required("cy").number()};
  // A focal length or principal point beyond a million pixels is no lens
  // (the image is at most 100000 px); 1e308 would pass "positive".
  constexpr double kLargestPx = 1e6;
  for (const char* key : {"fx", "fy", "cx", "cy"}) {
    const double value = intrinsics_field.child(key).number();
    if (std::abs(value) > kLargestPx) {
      char text[32];
      std::snprintf(text, sizeof text, "%g", value);
      intrinsics_field.child(key).fail("must be within a million pixels, got " + std::string(text));
    }
  }
  const Distortion distortion = readDistortion(field.required("distortion"));
  const RigidTransform rig_from_camera = readTransform(field.required("rig_from_camera"));

  FlatPort port;
  if (shared_port != nullptr) {
    if (field.has("port")) field.child("port").fail("the rig has a shared port; remove this one");
    port = portInCamera(*shared_port, rig_from_camera, field);
  } else {
    port = readPort(field.required("port"));
  }
  const Lens lens(ImageSize{static_cast<int>(size[0]), static_cast<int>(size[1])}, intrinsics,
                  distortion);
  return CameraEntry{RefractiveCamera(lens, port, media), rig_from_camera};
}

bool sameMedia(const Media& a, const Media& b) {
  for (Channel channel : kAllChannels) {
    if (a[channel].air != b[channel].air || a[channel].port != b[channel].port ||
        a[channel].water != b[channel].water) {
      return false;
    }
  }
  return true;
}

json indexJson(const Media& media, double RefractiveIndices::*index) {
  const double green = media[Channel::kGreen].*index;
  if (media[Channel::kRed].*index == green && media[Channel::kBlue].*index == green) return green;
  return json{{"red", media[Channel::kRed].*index},
              {"green", green},
              {"blue", media[Channel::kBlue].*index}};
}

json cameraJson(const RefractiveCamera& camera, const RigidTransform& rig_from_camera) {
  const Lens& lens = camera.lens();
  const Intrinsics& k = lens.intrinsics();
  json distortion{{"model", distortionModelName(lens.distortion().model)}};
  const auto& c = lens.distortion().coefficients;
  if (lens.distortion().model == DistortionModel::kOpenCv) {
    const char* keys[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
    for (int i = 0; i < 8; ++i) distortion[keys[i]] = c[i];
  } else if (lens.distortion().model == DistortionModel::kFisheye) {
    const char* keys[4] = {"k1", "k2", "k3", "k4"};
    for (int i = 0; i < 4; ++i) distortion[keys[i]] = c[i];
  }
  const FlatPort& port = camera.port();
  const Eigen::Quaterniond& q = rig_from_camera.rotation;
  const Eigen::Vector3d& t = rig_from_camera.translation;
  return json{
      {"image_size", {lens.imageSize().width, lens.imageSize().height}},
      {"intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}}},
      {"distortion", distortion},
      {"port",
       {{"normal", {port.normal.x(), port.normal.y(), port.normal.z()}},
        {"distance_m", port.distance_m},
        {"thickness_m", port.thickness_m},
        {"diameter_m", port.diameter_m}}},
      {"rig_from_camera",
       {{"rotation_wxyz", {q.w(), q.x(), q.y(), q.z()}}, {"translation_m", {t.x(), t.y(), t.z()}}}}};
}

json mediaJson(const Media& media) {
  return {{"air", indexJson(media, &RefractiveIndices::air)},
          {"port", indexJson(media, &RefractiveIndices::port)},
          {"water", indexJson(media, &RefractiveIndices::water)}};
}

}  // namespace

LoadedRig parseRigJson(const std::string& text, const std::string& source_name) {
  const json document = parseJsonStrictly(text, source_name);
  const JsonField root(document, "", source_name);
  root.expectObject(
      {"format", "description", "media", "environment", "wavelengths_nm", "port", "cameras", "calibration"});
  const std::string format = root.required("format").string();
  if (format != kFormat) {
    root.child("format").fail(std::string("must be \"") + kFormat + "\", got \"" + format + "\"");
  }
  if (root.has("description")) root.child("description").string();
  std::optional<RigOptics> rig_optics;
  optics::Warnings warnings;
  if (root.has("media") == root.has("environment")) {
    root.fail("give exactly one of media (the indices) and environment (to compute them)");
  }
  if (root.has("wavelengths_nm") && !root.has("environment")) {
    root.child("wavelengths_nm").fail("only an environment is evaluated at wavelengths");
  }
  Media media;
  if (root.has("media")) {
    media = readMedia(root.child("media"));
  } else {
    rig_optics = readOptics(root);
    media = mediaOf(*rig_optics, root, &warnings);
  }
  std::optional<FlatPort> shared_port;
  if (root.has("port")) shared_port = readPort(root.child("port"));

  const JsonField cameras = root.required("cameras");
  cameras.expectObject({"left", "right"});
  CameraEntry left = readCamera(cameras.required("left"), media, shared_port ? &*shared_port : nullptr);
  CameraEntry right =
      readCamera(cameras.required("right"), media, shared_port ? &*shared_port : nullptr);
  const RigidTransform right_from_left = right.rig_from_camera.inverse() * left.rig_from_camera;
  if (!(right_from_left.translation.norm() > 1e-4)) {
    cameras.fail("the two cameras sit at the same place: a stereo rig needs a baseline");
  }
  std::string calibration_json;
  if (root.has("calibration")) {
    if (!root.child("calibration").value().is_object()) root.child("calibration").fail("must be an object");
    calibration_json = root.child("calibration").value().dump();
  }
  for (std::string& warning : warnings) warning = source_name + ": " + warning;
  return LoadedRig{StereoRig{std::move(left.camera), std::move(right.camera), right_from_left},
                   rig_optics, warnings, calibration_json};
}

LoadedRig readRigFile(const std::string& path) { return parseRigJson(readFile(path), path); }

LoadedRig loadRigWithOptics(const std::string& spec) {
  if (spec == "default") {
    // The built-in rig's blue channel lies below Millard & Seaver's range: say so, as for any rig.
    LoadedRig loaded{defaultRig(), defaultRigOptics(), {}, {}};
    optics::mediaFromEnvironment(loaded.optics->environment, loaded.optics->wavelengths_nm, &loaded.warnings);
    for (std::string& warning : loaded.warnings) warning = "default rig: " + warning;
    return loaded;
  }
  return readRigFile(spec);
}

StereoRig loadRig(const std::string& spec) { return loadRigWithOptics(spec).rig; }

std::string rigToJson(const StereoRig& rig, const std::optional<RigOptics>& rig_optics,
                      const std::string& calibration_json) {
  json right = cameraJson(rig.right, rig.right_from_left.inverse());
  if (!sameMedia(rig.right.media(), rig.left.media())) right["media"] = mediaJson(rig.right.media());
  json document{{"format", kFormat},
                {"cameras", {{"left", cameraJson(rig.left, RigidTransform{})}, {"right", right}}}};
  if (rig_optics) {
    writeOptics(*rig_optics, document);
  } else {
    document["media"] = mediaJson(rig.left.media());
  }
  if (!calibration_json.empty()) document["calibration"] = json::parse(calibration_json);
  return document.dump(2) + "\n";
}

void writeRigFile(const StereoRig& rig, const std::string& path,
                  const std::optional<RigOptics>& rig_optics, ExistingFile existing,
                  const std::string& calibration_json) {
  writeFileAtomically(path, rigToJson(rig, rig_optics, calibration_json), existing);
}

}  // namespace hullmap
