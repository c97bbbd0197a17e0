// SPDX-License-Identifier: GPL-3.0-or-later
#include "rig/rig_file.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "optics/environment.h"
#include "rig/default_rig.h"

namespace hullmap {
namespace {

using nlohmann::json;

// The example of the rig-file format, as the README documents it.
json exampleRig() {
  const json camera = {
      {"image_size", {1024, 768}},
      {"intrinsics", {{"fx", 432.05}, {"fy", 432.05}, {"cx", 512.85}, {"cy", 404.85}}},
      {"distortion", {{"model", "none"}}},
      {"port", {{"normal", {0, 0, 1}}, {"distance_m", 0.005}, {"thickness_m", 0.012}, {"diameter_m", 0.19}}},
      {"rig_from_camera", {{"rotation_wxyz", {1, 0, 0, 0}}, {"translation_m", {0, 0, 0}}}}};
  json right = camera;
  right["rig_from_camera"]["translation_m"] = {0.1207, 0, 0};
  return {{"format", "hullmap-rig/1"},
          {"media", {{"air", 1.0}, {"port", 1.49}, {"water", 1.333}}},
          {"cameras", {{"left", camera}, {"right", right}}}};
}

StereoRig parse(const json& document) { return parseRigJson(document.dump(), "rig.json").rig; }

// The message of the InputError that parsing throws.
std::string errorOf(const json& document) {
  try {
    parse(document);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(RigFile, ReadsTheDocumentedExample) {
  const StereoRig rig = parse(exampleRig());
  EXPECT_NEAR(rig.baselineM(), 0.1207, 1e-12);
  EXPECT_NEAR(rig.right_from_left.translation.x(), -0.1207, 1e-12);
  EXPECT_EQ(rig.left.imageSize().width, 1024);
  EXPECT_DOUBLE_EQ(rig.left.media()[Channel::kRed].water, 1.333);
  EXPECT_DOUBLE_EQ(rig.right.port().thickness_m, 0.012);
}

TEST(RigFile, ReadsPerChannelMediaAndEveryDistortionModel) {
  json document = exampleRig();
  document["media"]["water"] = {{"red", 1.331}, {"green", 1.334}, {"blue", 1.338}};
  document["cameras"]["left"]["distortion"] = {{"model", "opencv"}, {"k1", -0.1}, {"k2", 0.02},
                                               {"p1", 0.001}, {"p2", -0.002}, {"k3", 0.0}};
  document["cameras"]["right"]["distortion"] = {{"model", "fisheye"}, {"k1", 0.01}, {"k4", -0.001}};
  const StereoRig rig = parse(document);
  EXPECT_DOUBLE_EQ(rig.left.media()[Channel::kBlue].water, 1.338);
  EXPECT_DOUBLE_EQ(rig.left.media()[Channel::kRed].water, 1.331);
  EXPECT_EQ(rig.left.lens().distortion().model, DistortionModel::kOpenCv);
  EXPECT_DOUBLE_EQ(rig.left.lens().distortion().coefficients[2], 0.001);  // p1 in OpenCV's order
  EXPECT_EQ(rig.right.lens().distortion().model, DistortionModel::kFisheye);
  EXPECT_DOUBLE_EQ(rig.right.lens().distortion().coefficients[3], -0.001);
}

TEST(RigFile, SharedPortPlaneIsSeenFromEachCamera) {
  json document = exampleRig();
  for (const char* side : {"left", "right"}) document["cameras"][side].erase("port");
  const double s = std::sin(0.05), c = std::cos(0.05);
  document["port"] = {{"normal", {s, 0, c}}, {"distance_m", 0.008}, {"thickness_m", 0.01}, {"diameter_m", 0.3}};
  const StereoRig rig = parse(document);
  EXPECT_NEAR(rig.left.port().distance_m, 0.008, 1e-15);
  // The right camera sits 12.07 cm along x, towards which the port tilts away.
  EXPECT_NEAR(rig.right.port().distance_m, 0.008 - s * 0.1207, 1e-15);
  EXPECT_NEAR((rig.right.port().normal - Eigen::Vector3d(s, 0, c)).norm(), 0, 1e-15);
}

TEST(RigFile, NamesEveryWrongField) {
  struct Case {
    std::function<void(json&)> break_it;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](json& d) { d["cameras"]["left"]["port"]["normal"] = {0, 0, 0}; },
       "cameras.left.port.normal: must not be the zero vector"},
      {[](json& d) { d["cameras"]["left"]["port"]["normal"] = {0, 0, 2}; },
       "cameras.left.port.normal: must be a unit vector"},
      {[](json& d) { d["cameras"]["left"]["port"]["normal"] = {0, 0, -1}; },
       "cameras.left.port: normal must point from the camera into the water"},
      {[](json& d) { d["cameras"]["right"]["port"]["thickness_m"] = -0.012; },
       "cameras.right.port.thickness_m: must be positive"},
      {[](json& d) { d["cameras"]["right"]["port"]["distance_m"] = 0; },
       "cameras.right.port.distance_m: must be positive"},
      {[](json& d) { d["media"]["water"] = 0.9; }, "media: red channel: water index must be at least 1"},
      {[](json& d) { d["media"]["port"] = {{"red", 1.49}, {"green", 1.49}}; }, "media.port.blue: missing"},
      {[](json& d) { d["cameras"]["left"]["image_size"] = {0, 768}; },
       "cameras.left.image_size: must be two whole numbers of pixels"},
      {[](json& d) { d["cameras"]["left"]["image_size"] = {1024}; },
       "cameras.left.image_size: must be an array of 2 numbers"},
      {[](json& d) { d["cameras"]["left"]["intrinsics"]["fx"] = -1; },
       "cameras.left.intrinsics.fx: must be positive"},
      {[](json& d) { d["cameras"]["left"]["intrinsics"]["fx"] = "432"; },
       "cameras.left.intrinsics.fx: must be a number"},
      {[](json& d) { d["cameras"]["left"]["intrinsics"]["skew"] = 0; },
       "cameras.left.intrinsics.skew: unknown key"},
      {[](json& d) { d["cameras"]["left"]["prot"] = 1; }, "cameras.left.prot: unknown key"},
      {[](json& d) { d["colour"] = 1; }, "colour: unknown key"},
      {[](json& d) { d["cameras"]["left"]["distortion"] = {{"model", "brown"}}; },
       "cameras.left.distortion.model: must be \"none\", \"opencv\" or \"fisheye\""},
      {[](json& d) { d["cameras"]["left"]["distortion"] = {{"model", "fisheye"}, {"p1", 0.1}}; },
       "cameras.left.distortion.p1: not a coefficient of model \"fisheye\""},
      {[](json& d) { d["cameras"]["right"]["rig_from_camera"]["rotation_wxyz"] = {1, 1, 0, 0}; },
       "cameras.right.rig_from_camera.rotation_wxyz: must be a unit quaternion"},
      {[](json& d) { d["cameras"]["right"]["rig_from_camera"]["translation_m"] = {0, 0, 0}; },
       "cameras: the two cameras sit at the same place"},
      {[](json& d) { d["cameras"]["right"]["rig_from_camera"]["translation_m"] = {1e308, 0, 0}; },
       "cameras.right.rig_from_camera.translation_m: must lie within 100 m of the rig's origin, got 1e+308 m"},
      {[](json& d) { d["cameras"]["left"]["intrinsics"]["fx"] = 1e308; },
       "cameras.left.intrinsics.fx: must be within a million pixels, got 1e+308"},
      {[](json& d) { d["cameras"]["left"]["intrinsics"]["cy"] = -2e6; },
       "cameras.left.intrinsics.cy: must be within a million pixels"},
      {[](json& d) { d["format"] = "hullmap-rig/2"; }, "format: must be \"hullmap-rig/1\""},
      {[](json& d) { d.erase("media"); }, "give exactly one of media (the indices) and environment"},
      {[](json& d) { d["cameras"].erase("right"); }, "cameras.right: missing"},
  };
  for (const Case& c : cases) {
    json document = exampleRig();
    c.break_it(document);
    const std::string message = errorOf(document);
    EXPECT_NE(message.find("rig.json: " + c.expected), std::string::npos)
        << "expected '" << c.expected << "', got '" << message << "'";
  }
}

TEST(RigFile, RejectsRepeatedKeys) {
  std::string text = exampleRig().dump();
  text.insert(text.find("\"format\""), "\"media\": {\"air\": 1, \"port\": 1.5, \"water\": 1.3}, ");
  try {
    parseRigJson(text, "twice.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("\"media\" appears twice"), std::string::npos) << error.what();
  }
}

TEST(RigFile, ACameraMayHaveMediaOfItsOwn) {
  json document = exampleRig();
  document["cameras"]["right"]["media"] = {{"air", 1.0}, {"port", 1.52}, {"water", 1.34}};
  const StereoRig rig = parse(document);
  EXPECT_DOUBLE_EQ(rig.right.media()[Channel::kGreen].port, 1.52);
  EXPECT_DOUBLE_EQ(rig.left.media()[Channel::kGreen].port, 1.49);
  const StereoRig reread = parseRigJson(rigToJson(rig), "written.json").rig;
  EXPECT_DOUBLE_EQ(reread.right.media()[Channel::kGreen].port, 1.52);
  EXPECT_DOUBLE_EQ(reread.left.media()[Channel::kGreen].port, 1.49);
}

json environmentRig() {
  json document = exampleRig();
  document.erase("media");
  document["environment"] = {
      {"water", {{"temperature_c", 12.0}, {"salinity_psu", 34.0}, {"depth_m", 8.0}, {"latitude_deg", 52.0}}},
      {"housing_air", {{"temperature_c", 18.0}, {"pressure_pa", 101000.0}, {"relative_humidity", 0.4}}},
      {"port_material", "pmma"}};
  document["wavelengths_nm"] = {{"red", 610}, {"green", 540}, {"blue", 465}};
  return document;
}

TEST(RigFile, ComputesMediaFromAnEnvironment) {
  const LoadedRig loaded = parseRigJson(environmentRig().dump(), "rig.json");
  ASSERT_TRUE(loaded.optics);
  // Only that blue (465 nm) lies below Millard & Seaver's 500 nm.
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings.front().find("wavelength"), std::string::npos);
  EXPECT_DOUBLE_EQ(loaded.optics->wavelengths_nm[Channel::kRed], 610);
  EXPECT_DOUBLE_EQ(*loaded.optics->environment.water.depth_m, 8.0);
  const Media expected = optics::mediaFromEnvironment(loaded.optics->environment, loaded.optics->wavelengths_nm, nullptr);
  EXPECT_DOUBLE_EQ(loaded.rig.left.media()[Channel::kBlue].water, expected[Channel::kBlue].water);
  EXPECT_GT(loaded.rig.left.media()[Channel::kBlue].water, loaded.rig.left.media()[Channel::kRed].water);
  // Written back with its environment, it reads the same.
  const LoadedRig reread = parseRigJson(rigToJson(loaded.rig, loaded.optics), "written.json");
  ASSERT_TRUE(reread.optics);
  EXPECT_DOUBLE_EQ(reread.rig.right.media()[Channel::kGreen].port, loaded.rig.right.media()[Channel::kGreen].port);
}

TEST(RigFile, EnvironmentErrorsAndWarningsNameTheFile) {
  json both = environmentRig();
  both["media"] = exampleRig()["media"];
  EXPECT_NE(errorOf(both).find("rig.json: give exactly one of media"), std::string::npos);
  json no_depth = environmentRig();
  no_depth["environment"]["water"].erase("depth_m");
  EXPECT_NE(errorOf(no_depth).find("environment.water: give exactly one of depth_m and pressure_dbar"), std::string::npos);
  json glass = environmentRig();
  glass["environment"]["port_material"] = "quartz";
  EXPECT_NE(errorOf(glass).find("environment.port_material: must be"), std::string::npos);
  json hot = environmentRig();
  hot["environment"]["water"]["temperature_c"] = 80.0;
  EXPECT_NE(errorOf(hot).find("rig.json: environment: "), std::string::npos);
  json warm = environmentRig();
  warm["environment"]["water"]["temperature_c"] = 32.0;
  const LoadedRig loaded = parseRigJson(warm.dump(), "warm.json");
  ASSERT_FALSE(loaded.warnings.empty());
  EXPECT_EQ(loaded.warnings.front().rfind("warm.json: ", 0), 0u);
  json wavelengths_without = exampleRig();
  wavelengths_without["wavelengths_nm"] = {{"red", 600}, {"green", 530}, {"blue", 460}};
  EXPECT_NE(errorOf(wavelengths_without).find("wavelengths_nm: only an environment"), std::string::npos);
}

TEST(RigFile, RejectsNonJsonAndNaN) {
  EXPECT_THROW(parseRigJson("{\"format\": ", "broken.json"), InputError);
  EXPECT_THROW(parseRigJson("{\"format\": \"hullmap-rig/1\", \"media\": NaN}", "nan.json"), InputError);
  EXPECT_THROW(readRigFile("/nonexistent/rig.json"), InputError);
}

TEST(RigFile, WritesWhatItReads) {
  const StereoRig original = defaultRig();
  const StereoRig reread = parseRigJson(rigToJson(original), "written.json").rig;
  EXPECT_EQ(rigToJson(reread), rigToJson(original));
  EXPECT_NEAR(reread.baselineM(), 0.1207, 1e-15);
  EXPECT_DOUBLE_EQ(reread.left.media()[Channel::kBlue].water, original.left.media()[Channel::kBlue].water);
  const Eigen::Vector3d point(0.2, 0.1, 0.9);
  EXPECT_EQ(*reread.right.project(point, Channel::kRed), *original.right.project(point, Channel::kRed));
}

TEST(RigFile, DefaultIsTheThesisRig) {
  const StereoRig rig = loadRig("default");
  EXPECT_NEAR(rig.baselineM(), 0.1207, 1e-12);
  EXPECT_DOUBLE_EQ(rig.left.lens().intrinsics().fx, 432.05);
  EXPECT_DOUBLE_EQ(rig.left.port().thickness_m, 0.012);
  EXPECT_DOUBLE_EQ(rig.left.port().diameter_m, 0.19);
}

}  // namespace
}  // namespace hullmap
