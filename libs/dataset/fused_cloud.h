// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace hullmap {

// One point of a dive's fused cloud (the fusion stage's output, the
// meshing stage's input): world frame, metres.
struct FusedPoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit, towards the cameras that saw it
  std::array<std::uint8_t, 3> rgb{};
  float confidence = 0;  // 0 to 1
  std::uint16_t views = 0;  // frames whose depth maps agree on it
};

// The fused cloud's file: binary little-endian PLY with the vertex
// properties x y z nx ny nz (float) red green blue (uchar) confidence
// (float) views (ushort), in that order (README, "Fusion and meshing").
//
// Written tile by tile without holding the cloud: points go to a hidden
// file beside the destination as they come, and finish() writes the
// header (whose count is known only then) and the points into a second
// hidden file that is renamed to `path`. Destroyed without finish(), both
// hidden files are removed and nothing appears at `path`.
class FusedCloudWriter {
 public:
  // InputError if `path` exists or its folder cannot take files.
  FusedCloudWriter(const std::string& path, std::vector<std::string> comments);
  ~FusedCloudWriter();
  FusedCloudWriter(const FusedCloudWriter&) = delete;
  FusedCloudWriter& operator=(const FusedCloudWriter&) = delete;

  void append(const std::vector<FusedPoint>& points);
  size_t pointsWritten() const { return count_; }
  // RuntimeFailure if the disk fails; InputError if `path` appeared meanwhile.
  void finish();

 private:
  std::string path_, body_path_;
  std::vector<std::string> comments_;
  std::ofstream body_;
  size_t count_ = 0;
};

// Reads a fused cloud; also any binary PLY with x y z (and nx ny nz, red
// green blue, confidence, views where it has them; else zero normals,
// grey, confidence 1, one view). InputError naming the file otherwise.
std::vector<FusedPoint> readFusedCloud(const std::string& path);

}  // namespace hullmap
