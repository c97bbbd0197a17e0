// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/survey.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <sstream>

#include "core/error.h"

namespace hullmap {
namespace {

// A smooth, bounded random motion: three sines of incommensurate
// frequencies (0.07 to 0.5 Hz, the slow sway of a vehicle holding station)
// with random phases, scaled to `amplitude`.
class Wobble {
 public:
  Wobble(std::mt19937_64& random, double amplitude) : amplitude_(amplitude) {
    std::uniform_real_distribution<double> phase(0, 2 * M_PI), frequency(0.07, 0.5);
    for (int i = 0; i < 3; ++i) {
      frequencies_[i] = 2 * M_PI * frequency(random);
      phases_[i] = phase(random);
    }
  }
  double at(double t) const {
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += std::sin(frequencies_[i] * t + phases_[i]);
    return amplitude_ * sum / 3;
  }

 private:
  double amplitude_;
  double frequencies_[3], phases_[3];
};

}  // namespace

std::string SurveyPlan::problem() const {
  std::ostringstream out;
  if (!(x_end_m > x_start_m)) out << "x_end_m must lie beyond x_start_m";
  else if (!(s_end_m >= s_start_m && s_start_m >= 0)) out << "s_end_m must not lie before s_start_m (>= 0)";
  else if (!(standoff_m > 0)) out << "standoff_m must be positive";
  else if (!(standoff_wander_m >= 0 && standoff_wander_m <= 0.5 * standoff_m)) {
    out << "standoff_wander_m must lie in 0 to half of standoff_m";
  }
  else if (!(speed_m_s > 0)) out << "speed_m_s must be positive";
  else if (!(frame_rate_hz > 0)) out << "frame_rate_hz must be positive";
  else if (!(transect_spacing_m > 0)) out << "transect_spacing_m must be positive";
  else if (!(wobble_deg >= 0 && wobble_deg < 45)) out << "wobble_deg must lie in [0, 45)";
  return out.str();
}

double transectSpacing(double field_of_view_rad, double standoff_m, double overlap) {
  return 2 * standoff_m * std::tan(0.5 * field_of_view_rad) * (1 - overlap);
}

std::vector<StampedPose> lawnMowerSurvey(const HullForm& hull, const SurveyPlan& plan, double time_offset_s) {
  if (const std::string problem = hull.problem(); !problem.empty()) throw InputError("hull: " + problem);
  if (const std::string problem = plan.problem(); !problem.empty()) throw InputError("survey: " + problem);
  if (plan.x_start_m < 0 || plan.x_end_m > hull.length_m || plan.s_end_m > hull.sectionLength()) {
    throw InputError("survey: the patch lies beyond the hull");
  }
  std::mt19937_64 random(plan.seed);
  const double amplitude = plan.wobble_deg * M_PI / 180;
  const Wobble pitch(random, amplitude), roll(random, amplitude), yaw(random, amplitude);
  // Drawn after the angles, so that a survey without a drift keeps the
  // wobble it had before the drift existed.
  const Wobble drift(random, plan.standoff_wander_m);

  const double step = plan.speed_m_s / plan.frame_rate_hz;  // metres between frames
  const int transects = 1 + static_cast<int>(std::floor((plan.s_end_m - plan.s_start_m) / plan.transect_spacing_m + 1e-9));
  const int frames_per_transect = 1 + static_cast<int>(std::floor((plan.x_end_m - plan.x_start_m) / step + 1e-9));
  std::vector<StampedPose> poses;
  // Each frame's time from counts, not summed frame after frame: a sum of
  // 0.2 s steps drifts off the decimal times (0.6000000000000001 s), which
  // dive.json and the TUM files would then carry.
  double turns_s = 0;  // the time spent turning between transects so far
  for (int transect = 0; transect < transects; ++transect) {
    const double s = plan.s_start_m + transect * plan.transect_spacing_m;
    const Eigen::Vector3d normal = hull.normalAt(s);
    // Camera axes in the world: forward into the hull, right back along the
    // ship, down = forward x right (x right, y down, z forward).
    const Eigen::Vector3d forward = -normal;
    const Eigen::Vector3d right = -Eigen::Vector3d::UnitX();
    const Eigen::Vector3d down = forward.cross(right);
    Eigen::Matrix3d level;
    level << right, down, forward;
    for (int frame = 0; frame < frames_per_transect; ++frame) {
      const double along = frame * step + plan.speed_m_s * time_offset_s;
      const double x = transect % 2 == 0 ? plan.x_start_m + along : plan.x_end_m - along;
      // Wobble about the camera's own axes: pitch about x, yaw about y, roll about z.
      const double time = turns_s + static_cast<double>(poses.size()) / plan.frame_rate_hz;
      const double moment = time + time_offset_s;
      const Eigen::Matrix3d wobble =
          (Eigen::AngleAxisd(pitch.at(moment), Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(yaw.at(moment), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(roll.at(moment), Eigen::Vector3d::UnitZ()))
              .toRotationMatrix();
      RigidTransform world_from_camera;
      world_from_camera.rotation = Eigen::Quaterniond(level * wobble).normalized();
      world_from_camera.translation = hull.pointAt(x, s) + (plan.standoff_m + drift.at(moment)) * normal;
      poses.push_back({time, world_from_camera});
    }
    turns_s += plan.transect_spacing_m / plan.speed_m_s;  // the turn to the next transect
  }
  return poses;
}

}  // namespace hullmap
