// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/trajectory.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"

namespace hullmap {

std::string trajectoryToTum(const std::vector<StampedPose>& poses) {
  std::string text = "# timestamp tx ty tz qx qy qz qw (world_from_camera, metres)\n";
  for (const StampedPose& pose : poses) {
    const Eigen::Vector3d& t = pose.world_from_camera.translation;
    // Products of many rotations let a quaternion's norm drift; the file's
    // readers (this one included) take only unit ones.
    const Eigen::Quaterniond q = pose.world_from_camera.rotation.normalized();
    char line[256];
    std::snprintf(line, sizeof line, "%.9f %.9f %.9f %.9f %.12f %.12f %.12f %.12f\n", pose.timestamp_s,
                  t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    text += line;
  }
  return text;
}

std::vector<StampedPose> parseTum(const std::string& text, const std::string& source_name) {
  std::vector<StampedPose> poses;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (isBlankOrComment(line)) continue;
    std::istringstream fields(line);
    double v[8];
    std::string field;
    int count = 0;
    bool numbers = true;
    while (fields >> field) {
      const std::optional<double> value = parseDecimal(field);
      if (count < 8 && value) v[count] = *value;
      numbers = numbers && value.has_value();
      ++count;
    }
    if (count != 8 || !numbers) {
      throw InputError(source_name + ": line " + std::to_string(number) +
                       ": expected 'timestamp tx ty tz qx qy qz qw'");
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1) > 1e-6) {
      throw InputError(source_name + ": line " + std::to_string(number) + ": the quaternion is not unit");
    }
    if (!poses.empty() && !(v[0] > poses.back().timestamp_s)) {
      throw InputError(source_name + ": line " + std::to_string(number) + ": timestamps must increase");
    }
    poses.push_back({v[0], RigidTransform{q.normalized(), Eigen::Vector3d(v[1], v[2], v[3])}});
  }
  return poses;
}

}  // namespace hullmap
