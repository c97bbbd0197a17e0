// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

#include "simulator/hull_appearance.h"
#include "simulator/paint_film.h"

namespace hullmap {
namespace {

// Luminance (Rec. 709 weights) of a linear colour.
double luminance(const Eigen::Vector3f& colour) {
  return 0.2126 * colour[0] + 0.7152 * colour[1] + 0.0722 * colour[2];
}

struct Spread {
  double mean = 0, relative_deviation = 0, lowest = INFINITY, highest = -INFINITY;
};

// The luminance of the albedo over a square of plating between welds
// (x 10 to 10.5 m, s 1 to 1.5 m: no weld within 4 cm), every 0.5 mm.
Spread paintLuminance(const HullAppearance& appearance) {
  double sum = 0, square = 0;
  Spread spread;
  int count = 0;
  for (double x = 10; x < 10.5; x += 0.0005) {
    for (double s = 1; s < 1.5; s += 0.0005) {
      const double value = luminance(appearance.detailAt(x, s).albedo);
      sum += value;
      square += value * value;
      spread.lowest = std::min(spread.lowest, value);
      spread.highest = std::max(spread.highest, value);
      ++count;
    }
  }
  spread.mean = sum / count;
  spread.relative_deviation = std::sqrt(square / count - spread.mean * spread.mean) / spread.mean;
  return spread;
}

TEST(Paint, AFreshCoatVariesByAFewPercentNotInAPattern) {
  const Spread fresh = paintLuminance(HullAppearance(1, HullStructure{}, HullCondition::kFreshlyPainted));
  // A real coating's texture is a few percent of its brightness.
  EXPECT_GT(fresh.relative_deviation, 0.005);
  EXPECT_LT(fresh.relative_deviation, 0.04);
  EXPECT_GT(fresh.lowest, 0.85 * fresh.mean);
  EXPECT_LT(fresh.highest, 1.15 * fresh.mean);
}

TEST(Paint, TheShadeOfTheFilmStaysWithinAFewPercentOfOne) {
  const PaintFilm film(4);
  for (double x = 3; x < 3.4; x += 0.0007) {
    for (double s = 2; s < 2.4; s += 0.0011) {
      const double shade = film.shade(x, s);
      ASSERT_GT(shade, 0.9);
      ASSERT_LT(shade, 1.1);
    }
  }
}

TEST(Paint, RunsAndSagsAreReliefBelowTheirBoundOnAFreshHull) {
  const HullStructure plating;
  const HullAppearance fresh(2, plating, HullCondition::kFreshlyPainted);
  double highest = 0;
  int thickened = 0, count = 0;
  for (double x = 10; x < 12; x += 0.001) {
    for (double s = 1; s < 2.5; s += 0.001) {
      const double height = fresh.detailAt(x, s).height_m - plating.steelHeight(x, s);
      highest = std::max(highest, height);
      thickened += height > 1e-5;
      ++count;
    }
  }
  EXPECT_LE(highest, PaintFilm::kThickestExcessM);
  EXPECT_GT(highest, 0.5 * PaintFilm::kThickestExcessM);
  // Runs and sags are rare defects: well under a percent of the area.
  EXPECT_GT(thickened, 0);
  EXPECT_LT(thickened, count / 100);
  EXPECT_LE(highest + plating.weld_height_m, fresh.highestRelief());
}

TEST(Paint, AFreshHullHasNoFoulingNoWearAndNoBlisters) {
  HullStructure structure;
  structure.sea_chest = SeaChest{};
  const HullAppearance fresh(1, structure, HullCondition::kFreshlyPainted);
  const HullAppearance in_service(1, structure, HullCondition::kInService);
  EXPECT_EQ(fresh.condition(), HullCondition::kFreshlyPainted);
  for (int region : {kSeaChestRegion, 1 + 100 * 10 + 2, 1 + 100 * 11 + 3}) {
    EXPECT_EQ(fresh.macrofoulingCover(region), 0) << region;
    EXPECT_EQ(fresh.levelOfFouling(region), 0) << region;
  }
  EXPECT_GT(in_service.macrofoulingCover(kSeaChestRegion), 0);
  // In service the coating differs from the fresh one (wear, scratches,
  // blisters, rust, slime, fouling) over much of the hull; the fresh
  // coat's colour stays within a few percent of its red everywhere.
  int differs = 0, count = 0;
  const Eigen::Vector3f red(0.42f, 0.10f, 0.07f);
  for (double x = 10.4; x < 11.4; x += 0.002) {
    for (double s = 2.0; s < 2.7; s += 0.002) {
      if (structure.inSeaChest(x, s)) continue;
      const SurfaceDetail clean = fresh.detailAt(x, s), used = in_service.detailAt(x, s);
      ASSERT_LT((clean.albedo - red).cwiseAbs().maxCoeff(), 0.1f * 0.42f) << x << " " << s;
      differs += (clean.albedo - used.albedo).norm() > 0.02f;
      ++count;
    }
  }
  EXPECT_GT(differs, count / 10);
}

TEST(Paint, InServiceTheCoatingIsBlisteredAndStainedBelowTheWelds) {
  const HullStructure plating;
  const HullAppearance in_service(3, plating, HullCondition::kInService);
  const HullAppearance fresh(3, plating, HullCondition::kFreshlyPainted);
  // Blisters: relief that the fresh hull lacks, below their bound.
  int blistered = 0;
  for (double x = 5; x < 9; x += 0.001) {
    for (double s = 1; s < 1.5; s += 0.001) {
      const double extra = in_service.detailAt(x, s).height_m - fresh.detailAt(x, s).height_m;
      ASSERT_LE(extra, PaintDamage::kHighestBlisterM + 0.0034);
      blistered += extra > 5e-5 && extra <= PaintDamage::kHighestBlisterM;
    }
  }
  EXPECT_GT(blistered, 0);
  // Rust: just below the seam weld at s = 2.6 m the paint is more often
  // orange-brown (more green in it) than 40 cm further down.
  auto rusty = [&](double s) {
    int found = 0;
    for (double x = 0; x < 30; x += 0.001) {
      for (double ds : {0.0, 0.004, 0.008}) {
        const Eigen::Vector3f colour = in_service.detailAt(x, s + ds).albedo;
        // Rust keeps the paint's red and adds green; slime darkens the red.
        found += colour[0] > 0.38f && colour[1] > 0.13f && colour[1] < 0.3f;
      }
    }
    return found;
  };
  EXPECT_GT(rusty(2.6 + 0.006), 2 * rusty(2.6 + 0.4) + 50);
}

TEST(Paint, TheSameSeedGivesTheSameHullAndAnotherSeedAnother) {
  const HullAppearance a(7, HullStructure{}), b(7, HullStructure{}), c(8, HullStructure{});
  int differs = 0;
  for (double x = 10; x < 10.2; x += 0.0005) {
    const double s = 2.0 + 0.3 * (x - 10);
    const SurfaceDetail da = a.detailAt(x, s), db = b.detailAt(x, s), dc = c.detailAt(x, s);
    ASSERT_EQ(da.albedo, db.albedo);
    ASSERT_EQ(da.height_m, db.height_m);
    differs += da.albedo != dc.albedo;
  }
  EXPECT_GT(differs, 300);
}

TEST(Paint, NamesTheHullConditions) {
  EXPECT_EQ(hullConditionFromName("none"), HullCondition::kFreshlyPainted);
  EXPECT_EQ(hullConditionFromName("normal"), HullCondition::kInService);
  EXPECT_FALSE(hullConditionFromName("heavy"));
  for (const std::string& name : hullConditionNames()) EXPECT_EQ(hullConditionName(*hullConditionFromName(name)), name);
}

}  // namespace
}  // namespace hullmap
