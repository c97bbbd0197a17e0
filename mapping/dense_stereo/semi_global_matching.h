// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>

#include "stereo/epipolar_curves.h"

namespace hullmap {

// Semi-global matching (Hirschmüller 2008) of two pseudo-rectified grey
// images, along the epipolar curves rather than the rows:
// - the matching cost of left pixel (x, y) at disparity d is the Hamming
//   distance of its 9 x 7 modified census (census.h, its samples 2 px
//   apart, on the images slightly blurred) to the right image's at
//   (x - d, y + bend(x, y, d)), the bend's fraction blending the two
//   rows around it;
// - eight paths aggregate the costs with penalties P1 for a change of one
//   disparity and P2 for a larger jump, P2 scaled down across intensity
//   edges (where depth jumps are likely);
// - the winner at each pixel, refined to a fraction of a disparity by a
//   V (equiangular) fit through its neighbours' aggregated costs;
// - kept only if its whole disparity range lies inside the right image
//   (near the left edge the surface may be out of the right camera's view,
//   and the best of what is left is then a wrong match), it is not at an
//   end of the range, it is unique (the best beats every disparity not next
//   to it by `uniqueness`), agrees with the right image's own winner
//   within one disparity (left-right check), has texture (the census cost
//   varies over the disparities by `least_cost_contrast` bits at least),
//   and belongs to a region of consistent disparity larger than
//   `speckle_px` pixels.
// The defaults were chosen on the simulator's demo dive with realistic
// paint (a fresh coat's texture 1.3 to 1.7 % of its brightness), on 13 of
// its frames (every tenth; `hullmap eval depth --rig`, over the covisible
// pixels), one change at a time on 16-bit fine grey images: the earlier
// blur of 1 px, P1 = 14, P2 = 250, 8 % uniqueness, 2 bits of texture and
// 300 px speckles gave depth for 50.4 % of the pixels, 16.9 % of them
// more than 1 % off, with a median error of 1.5 mm; a blur of 4 px
// instead, 66.4 %, 7.0 % and 1.3 mm (the paint's texture lies at
// coarser scales than the sensor's noise, which the blur averages away);
// then P1 = 40 and P2 = 255, 71.2 %, 1.8 % and 0.8 mm (a hull is smooth:
// strong smoothness carries the disparity across the paint's faintest
// stretches); then 2 % uniqueness, no texture filter and 600 px
// speckles, 73.9 %, 1.8 % and 0.8 mm, with a mean error of 1.5 mm (the
// speckles alone, measured with a 17 px alignment window, took the mean
// from 2.1 to 1.5 mm: the islands they drop are wrong matches). Then the
// census's samples further apart (census.h: on a blurred image
// neighbouring pixels tell nearly the same, and a wider window sees more
// of the paint's stipple; the window also keeps its matches further from
// the pictures' black borders): 2 px apart with a blur of 3 px and 1,200 px
// speckles, 75.6 %, 1.6 % and 0.7 mm, a mean of 1.1 mm; 3 px apart with a
// blur of 2 px, 77.5 %, 1.6 % and 0.6 mm, a mean of 1.05 mm (with 600 px
// speckles the mean was 1.5 mm, 2.6 times the median: islands of wrong
// matches up to a thousand pixels); 4 px apart, 76.7 %, with 0.54 % of
// the estimates more than 5 % off. Over the whole dive, the mesh chose
// between the two best (`fuse` and `mesh` on all 130 frames, then `eval
// mesh`, F-score at 1 / 2 / 5 mm): 2 px apart 0.805 / 0.867 / 0.925, 3 px
// apart 0.801 / 0.860 / 0.917 (the 9 x 7 window, 0.805 / 0.871 / 0.927):
// the wider window rounds off the sea chest's grating, whose bars the
// mesh needs more than the flat plates need the last points of coverage.
struct SemiGlobalOptions {
  int min_disparity = 0;          // searched: min_disparity .. min_disparity + disparities - 1
  int disparities = 128;
  double prefilter_sigma_px = 3.0;  // a Gaussian blur before the census (0: none)
  int census_step_px = 2;         // between the census window's samples
  int p1 = 40;                    // penalties, in census bits
  int p2 = 255;
  double uniqueness = 0.02;       // the best at least this fraction below the next best
  int least_cost_contrast = 0;    // bits between the best and the mean cost (0: no texture filter)
  int speckle_px = 1200;          // smaller islands of disparity are dropped
  double speckle_step = 1.5;      // disparities differing by more start another island
};

// The steps of an 8-bit grey level in a 16-bit image the matcher takes:
// faint paint is a few grey levels of texture, and its fractions count
// (refractive_stereo.h).
constexpr int kFineGreyLevels = 256;

struct DisparityMap {
  cv::Mat1f disparity;   // pseudo-rectified left geometry; NaN where invalid
  cv::Mat1f confidence;  // 0 (ambiguous) to 1 (one clear minimum); 0 where invalid
};

// The matcher's scratch memory (a 16-bit path sum and a cost byte per
// pixel and disparity, 300 MB at 1024 x 768 and 128 disparities), kept
// between pairs: fresh pages cost the kernel a fifth of a pair's time to
// clear. One per pair matched at a time; it grows to the largest pair.
class MatchingWorkspace {
 public:
  MatchingWorkspace();
  ~MatchingWorkspace();
  MatchingWorkspace(const MatchingWorkspace&) = delete;
  MatchingWorkspace& operator=(const MatchingWorkspace&) = delete;
  size_t bytes() const;  // its two volumes (the census images and blurred images besides are a few MB)

  struct Buffers;  // the matcher's own
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

// `bends`: the epipolar curves' bend table from min_disparity on (at
// least options.disparities of them); null for images whose epipolar curves are rows
// (a pinhole stereo pair rectified the usual way). Both images of one
// size and type: 8-bit grey (CV_8UC1) or 16-bit fine grey (CV_16UC1, in
// kFineGreyLevels steps of an 8-bit level); at least 3 disparities from
// min_disparity >= 0 (InputError
// otherwise). Two threads, one sweeping down the image and one up. With
// the caller's workspace it takes width x height x disparities x 3 bytes
// of it; without one, the sums of a block of rows at a time and the
// sweeps' states every block (about a sixth of that at 1282 x 1110 and
// 128 disparities), working out half the path steps twice: the same
// disparities, for a process that matches one pair and whose fresh pages
// the kernel would otherwise clear.
DisparityMap matchSemiGlobal(const cv::Mat& left, const cv::Mat& right, const BendTable* bends,
                             const SemiGlobalOptions& options = {}, MatchingWorkspace* workspace = nullptr);

}  // namespace hullmap
