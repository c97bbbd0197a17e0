// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>

namespace hullmap {

// The antifouling coat as the painters left it, in surface coordinates (x
// along the ship, s down the section; hull_form.h). A real coating's
// texture is faint: its brightness varies by a few percent, not in a
// pattern a stereo matcher could lock on to. Two things vary:
// - its shade, a factor near 1 on the paint's colour: the roller's
//   stipple (an orange-peel texture of 1 to 3 mm), the laps of the
//   roller's strokes (strips 23 cm wide, the width of a common roller,
//   running down the side, each a little thicker or thinner than the
//   next), and slow weathering over centimetres to decimetres;
// - its thickness where the wet film slid down before it set: runs
//   (narrow tongues 4 to 10 mm wide and 3 to 12 cm long) and sags
//   (curtains 10 to 30 cm wide that slid 1.5 to 4 cm), each thicker
//   towards a rounded lip along its lower edge. That thickness is relief:
//   it is part of the surface the ground truth holds.
// Paint runs down the section (+s), which is downwards on the side and the
// bilge, where the presets survey; on the flat bottom paint drips rather
// than runs, which this does not model. Deterministic for a seed.
class PaintFilm {
 public:
  // The thickest the film's runs and sags stand above the even coat.
  static constexpr double kThickestExcessM = 0.00032;

  explicit PaintFilm(std::uint64_t seed) : seed_(seed) {}

  // The factor on the paint's colour at (x, s): 1 within a few percent.
  double shade(double x, double s) const;
  // How much thicker than the even coat the film is at (x, s), metres.
  double excessThickness(double x, double s) const;

 private:
  std::uint64_t key(std::uint64_t layer) const;
  std::uint64_t seed_;
};

}  // namespace hullmap
