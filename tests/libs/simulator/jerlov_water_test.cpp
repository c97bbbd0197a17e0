// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/jerlov_water.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hullmap {
namespace {

TEST(JerlovWater, GivesTheTabulatedCoefficientsAndInterpolatesBetweenThem) {
  // Jerlov 1976, Table XXVII.
  EXPECT_DOUBLE_EQ(jerlovDiffuseAttenuation("I", 450), 0.019);
  EXPECT_DOUBLE_EQ(jerlovDiffuseAttenuation("3C", 600), 0.33);
  EXPECT_DOUBLE_EQ(jerlovDiffuseAttenuation("9C", 525), 0.78);
  EXPECT_NEAR(jerlovDiffuseAttenuation("3C", 530), 0.20 + 0.2 * (0.19 - 0.20), 1e-15);
  EXPECT_THROW(jerlovDiffuseAttenuation("3C", 650), InputError);
  EXPECT_THROW(jerlovDiffuseAttenuation("4C", 500), InputError);
}

TEST(JerlovWater, TurbidCoastalWaterDimsEveryChannelMoreThanOceanWater) {
  const PerChannel<double> wavelengths{{600, 530, 460}};
  const WaterOptics ocean = jerlovWater("IB", wavelengths), coast = jerlovWater("7C", wavelengths);
  for (Channel channel : kAllChannels) {
    EXPECT_GT(coast.direct_attenuation_per_m[channel], ocean.direct_attenuation_per_m[channel]) << channelName(channel);
  }
  // Red fades fastest in ocean water; blue in turbid coastal water.
  EXPECT_GT(ocean.direct_attenuation_per_m[Channel::kRed], ocean.direct_attenuation_per_m[Channel::kBlue]);
  EXPECT_GT(coast.direct_attenuation_per_m[Channel::kBlue], coast.direct_attenuation_per_m[Channel::kRed]);
}

}  // namespace
}  // namespace hullmap
