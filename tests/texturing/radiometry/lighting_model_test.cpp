// SPDX-License-Identifier: GPL-3.0-or-later
// The lighting model's gain, part by part, against figures worked by hand;
// its JSON; and the 8-bit values' gamma both ways.
#include "radiometry/lighting_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"

namespace hullmap {
namespace {

const ImageSize kImage{1024, 768};
const Eigen::Vector2d kCentre(511.5, 383.5);  // (width - 1) / 2, (height - 1) / 2

// A model whose every coefficient differs: per channel, per camera.
LightingModel everyCoefficientApart() {
  LightingModel model;
  model.attenuation_per_m = {0.3, 0.2, 0.35};
  for (int c = 0; c < 3; ++c) {
    model.flat_field[1][c] = {-1.2 + 0.1 * c, 0.3, 0.05 * c};  // left
    model.flat_field[0][c] = {-0.8 - 0.1 * c, 0.1, -0.02};     // right
  }
  model.reference_distance_m = 0.7;
  return model;
}

// The pixel on the image's diagonal from its centre towards its
// bottom-right corner at radial position rho.
Eigen::Vector2d pixelAtRadius(double rho) { return kCentre + rho * kCentre; }

TEST(LightingModel, GainIsOneAtTheImageCentreTheReferenceDistanceAndSquareIncidence) {
  const LightingModel model = everyCoefficientApart();
  for (int c = 0; c < 3; ++c) {
    for (const bool left : {true, false}) {
      EXPECT_DOUBLE_EQ(model.gain(c, left, kCentre, kImage, 0.7, 1.0), 1.0) << "channel " << c << " left " << left;
    }
  }
}

TEST(LightingModel, GainFollowsTheCosineOfIncidence) {
  const LightingModel model = everyCoefficientApart();
  EXPECT_DOUBLE_EQ(model.gain(1, true, kCentre, kImage, 0.7, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(model.gain(2, false, kCentre, kImage, 0.7, 0.25), 0.25);
}

TEST(LightingModel, GainFallsAsTheInverseSquareOfDistanceRelativeToTheReference) {
  LightingModel model = everyCoefficientApart();
  model.attenuation_per_m = {0, 0, 0};
  EXPECT_DOUBLE_EQ(model.gain(0, true, kCentre, kImage, 1.4, 1.0), 0.25);  // twice as far
  EXPECT_DOUBLE_EQ(model.gain(0, true, kCentre, kImage, 0.35, 1.0), 4.0);  // half as far
  EXPECT_DOUBLE_EQ(model.gain(2, false, kCentre, kImage, 0.7 * 3, 1.0), 1.0 / 9);
}

TEST(LightingModel, GainIsAttenuatedOverTheWayThereAndBackBeyondTheReference) {
  const LightingModel model = everyCoefficientApart();
  // With the 1/r^2 taken out: exp(-2 beta (r - r0)), beta the channel's own.
  const double r = 1.2, spread = (0.7 * 0.7) / (r * r);
  EXPECT_NEAR(model.gain(0, true, kCentre, kImage, r, 1.0) / spread, std::exp(-2 * 0.3 * 0.5), 1e-15);
  EXPECT_NEAR(model.gain(1, true, kCentre, kImage, r, 1.0) / spread, std::exp(-2 * 0.2 * 0.5), 1e-15);
  EXPECT_NEAR(model.gain(2, false, kCentre, kImage, r, 1.0) / spread, std::exp(-2 * 0.35 * 0.5), 1e-15);
  // Nearer than the reference, brighter than the spread alone.
  const double near = 0.4, near_spread = (0.7 * 0.7) / (near * near);
  EXPECT_NEAR(model.gain(2, true, kCentre, kImage, near, 1.0) / near_spread, std::exp(2 * 0.35 * 0.3), 1e-14);
}

TEST(LightingModel, FlatFieldIsTheExponentOfAnEvenPolynomialInTheRadialPosition) {
  LightingModel model;
  model.reference_distance_m = 0.7;
  model.flat_field[1][1] = {-1.2, 0.3, 0.1};
  // rho = 0.5: log F = -1.2 / 4 + 0.3 / 16 + 0.1 / 64 = -0.2796875.
  EXPECT_NEAR(model.gain(1, true, pixelAtRadius(0.5), kImage, 0.7, 1.0), std::exp(-0.2796875), 1e-12);
  // rho = 1 (the corner): log F = -1.2 + 0.3 + 0.1 = -0.8.
  EXPECT_NEAR(model.gain(1, true, Eigen::Vector2d(1023, 767), kImage, 0.7, 1.0), std::exp(-0.8), 1e-12);
  EXPECT_NEAR(model.gain(1, true, Eigen::Vector2d(0, 0), kImage, 0.7, 1.0), std::exp(-0.8), 1e-12);
  // The other channels' and the right camera's flat fields are still 1.
  EXPECT_DOUBLE_EQ(model.gain(0, true, pixelAtRadius(0.5), kImage, 0.7, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(model.gain(1, false, pixelAtRadius(0.5), kImage, 0.7, 1.0), 1.0);
}

TEST(LightingModel, EachCameraAndChannelUsesItsOwnFlatField) {
  const LightingModel model = everyCoefficientApart();
  const double rho = 0.8, rho2 = rho * rho;
  const auto log_flat_field = [&](const std::array<double, 3>& a) {
    return a[0] * rho2 + a[1] * rho2 * rho2 + a[2] * rho2 * rho2 * rho2;
  };
  for (int c = 0; c < 3; ++c) {
    const double left_expected = std::exp(log_flat_field({-1.2 + 0.1 * c, 0.3, 0.05 * c}));
    const double right_expected = std::exp(log_flat_field({-0.8 - 0.1 * c, 0.1, -0.02}));
    EXPECT_NEAR(model.gain(c, true, pixelAtRadius(rho), kImage, 0.7, 1.0), left_expected, 1e-12) << "channel " << c;
    EXPECT_NEAR(model.gain(c, false, pixelAtRadius(rho), kImage, 0.7, 1.0), right_expected, 1e-12) << "channel " << c;
  }
  // The parts multiply: flat field, cosine, spread and attenuation at once.
  const double r = 0.9;
  EXPECT_NEAR(model.gain(2, false, pixelAtRadius(rho), kImage, r, 0.6),
              std::exp(log_flat_field({-1.0, 0.1, -0.02})) * 0.6 * std::exp(-2 * 0.35 * (r - 0.7)) * (0.49 / (r * r)),
              1e-12);
}

TEST(LightingModel, RadialPositionIsZeroAtTheCentreAndOneAtEachCorner) {
  EXPECT_DOUBLE_EQ(radialPosition(kCentre, kImage), 0.0);
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0, 0), Eigen::Vector2d(1023, 0), Eigen::Vector2d(0, 767),
                                        Eigen::Vector2d(1023, 767)}) {
    EXPECT_DOUBLE_EQ(radialPosition(corner, kImage), 1.0) << corner.transpose();
  }
  // The middle of the right edge: 511.5 px over half the diagonal, 639.3 px.
  EXPECT_NEAR(radialPosition(Eigen::Vector2d(1023, 383.5), kImage), 511.5 / std::hypot(511.5, 383.5), 1e-15);
  EXPECT_NEAR(radialPosition(pixelAtRadius(0.25), kImage), 0.25, 1e-15);
}

TEST(LightingModel, StoredValuesAndLinearIntensityAreInverseOverEveryByte) {
  for (int v = 0; v <= 255; ++v) EXPECT_EQ(storedValue(linearIntensity(v)), v) << v;
  EXPECT_DOUBLE_EQ(linearIntensity(0), 0.0);
  EXPECT_DOUBLE_EQ(linearIntensity(255), 1.0);
  EXPECT_NEAR(linearIntensity(128), std::pow(128.0 / 255, 2.2), 1e-15);  // a 2.2 gamma: 0.2195
  EXPECT_NEAR(linearIntensity(128), 0.2195, 1e-4);
  // Rounded and clamped.
  EXPECT_EQ(storedValue(0.2195), 128);
  EXPECT_EQ(storedValue(4.0), 255);
  EXPECT_EQ(storedValue(-0.5), 0);
}

TEST(LightingModel, JsonRoundTripsEveryCoefficientExactly) {
  LightingModel model = everyCoefficientApart();
  model.attenuation_per_m[1] = 0.1 + 0.2;  // not a short decimal
  model.flat_field[0][2][1] = 1.0 / 3;
  model.reference_distance_m = std::sqrt(0.5);
  const auto expect_equal = [&](const LightingModel& back) {
    EXPECT_EQ(back.reference_distance_m, model.reference_distance_m);
    EXPECT_EQ(back.attenuation_per_m, model.attenuation_per_m);
    EXPECT_EQ(back.flat_field, model.flat_field);
  };
  expect_equal(LightingModel::fromJson(model.toJson(), "lighting.json"));
  // Through its text as well, as a file holds it.
  expect_equal(LightingModel::fromJson(nlohmann::json::parse(model.toJson().dump()), "lighting.json"));
  // The two cameras are not swapped in the file.
  using Coefficients = std::array<double, 3>;
  EXPECT_EQ(model.toJson()["flat_field"]["left"]["blue"].get<Coefficients>(), model.flat_field[1][0]);
  EXPECT_EQ(model.toJson()["flat_field"]["right"]["red"].get<Coefficients>(), model.flat_field[0][2]);
}

// The InputError's message where fromJson refuses `json`, or "" where it does not.
std::string refusal(const nlohmann::json& json) {
  try {
    LightingModel::fromJson(json, "dive/lighting.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(LightingModel, FromJsonRefusesAModelMissingAnyFieldNamingTheFile) {
  const nlohmann::json whole = everyCoefficientApart().toJson();
  ASSERT_EQ(refusal(whole), "");
  const std::vector<std::vector<std::string>> fields = {
      {"reference_distance_m"},         {"attenuation_per_m"},          {"attenuation_per_m", "blue"},
      {"attenuation_per_m", "red"},     {"flat_field"},                 {"flat_field", "left"},
      {"flat_field", "right"},          {"flat_field", "left", "green"}, {"flat_field", "right", "red"}};
  for (const std::vector<std::string>& path : fields) {
    nlohmann::json json = whole;
    nlohmann::json* parent = &json;
    for (size_t i = 0; i + 1 < path.size(); ++i) parent = &(*parent)[path[i]];
    parent->erase(path.back());
    const std::string message = refusal(json);
    EXPECT_NE(message.find("dive/lighting.json"), std::string::npos) << path.back() << ": '" << message << "'";
  }
  // A field of the wrong kind, and a flat field of two coefficients.
  nlohmann::json text = whole;
  text["attenuation_per_m"]["green"] = "murky";
  EXPECT_NE(refusal(text).find("dive/lighting.json"), std::string::npos);
  nlohmann::json short_field = whole;
  short_field["flat_field"]["left"]["blue"] = {-1.2, 0.3};
  EXPECT_NE(refusal(short_field).find("dive/lighting.json"), std::string::npos);
  // Not even an object.
  EXPECT_NE(refusal(nlohmann::json::array({1, 2})).find("dive/lighting.json"), std::string::npos);
  // A reference distance that is not positive.
  nlohmann::json zero = whole;
  zero["reference_distance_m"] = 0.0;
  EXPECT_NE(refusal(zero).find("dive/lighting.json"), std::string::npos);
}

}  // namespace
}  // namespace hullmap
