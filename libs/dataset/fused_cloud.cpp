// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/fused_cloud.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_check.h"
#include "dataset/ply_file.h"

namespace hullmap {
namespace {

constexpr size_t kBytesPerPoint = 6 * sizeof(float) + 3 + sizeof(float) + sizeof(std::uint16_t);

// A unique hidden file beside `path` (mkstemp), closed; its name.
std::string hiddenFileBeside(const std::string& path, const char* purpose) {
  const size_t slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  std::string hidden = folder + "." + name + "." + purpose + ".XXXXXX";
  const int fd = mkstemp(hidden.data());
  if (fd < 0) throw InputError(path + ": cannot write beside it: " + std::strerror(errno));
  ::close(fd);
  return hidden;
}

}  // namespace

FusedCloudWriter::FusedCloudWriter(const std::string& path, std::vector<std::string> comments)
    : path_(path), comments_(std::move(comments)) {
  checkNewFile(path);
  body_path_ = hiddenFileBeside(path, "points");
  body_.open(body_path_, std::ios::binary | std::ios::trunc);
  if (!body_) {
    std::remove(body_path_.c_str());
    throw InputError(path + ": cannot write beside it");
  }
}

FusedCloudWriter::~FusedCloudWriter() {
  if (body_.is_open()) body_.close();
  std::remove(body_path_.c_str());
}

void FusedCloudWriter::append(const std::vector<FusedPoint>& points) {
  std::string bytes;
  bytes.reserve(points.size() * kBytesPerPoint);
  for (const FusedPoint& point : points) {
    appendPlyBytes(bytes, point.position.data(), 3 * sizeof(float));
    appendPlyBytes(bytes, point.normal.data(), 3 * sizeof(float));
    appendPlyBytes(bytes, point.rgb.data(), 3);
    appendPlyBytes(bytes, &point.confidence, sizeof(float));
    appendPlyBytes(bytes, &point.views, sizeof(std::uint16_t));
  }
  body_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!body_) throw RuntimeFailure(path_ + ": cannot write the points (disk full?)");
  count_ += points.size();
}

void FusedCloudWriter::finish() {
  body_.close();
  if (!body_) throw RuntimeFailure(path_ + ": cannot write the points (disk full?)");
  std::string header = plyHeaderStart(comments_);
  header += "element vertex " + std::to_string(count_) +
            "\nproperty float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property float confidence\nproperty ushort views\nend_header\n";
  const std::string whole_path = hiddenFileBeside(path_, "whole");
  bool written = false;
  {
    std::ofstream whole(whole_path, std::ios::binary | std::ios::trunc);
    std::ifstream body(body_path_, std::ios::binary);
    whole << header << body.rdbuf();
    whole.flush();
    written = whole && body && static_cast<size_t>(whole.tellp()) == header.size() + count_ * kBytesPerPoint;
  }
  if (!written) {
    std::remove(whole_path.c_str());
    throw RuntimeFailure(path_ + ": cannot write the cloud (disk full?)");
  }
  // kKeep: fails if the user made `path` meanwhile, instead of replacing it.
  publishFileAtomically(whole_path, path_, ExistingFile::kKeep);
}

std::vector<FusedPoint> readFusedCloud(const std::string& path) {
  const PlyContent ply = readPly(path, PlyReadOptions{false, {}});
  const auto column = [&](const char* name) -> const std::vector<float>* {
    return ply.hasVertexProperty(name) ? &ply.vertex_properties.at(name) : nullptr;
  };
  const std::vector<float>*x = column("x"), *y = column("y"), *z = column("z");
  const std::vector<float>*nx = column("nx"), *ny = column("ny"), *nz = column("nz");
  const std::vector<float>*red = column("red"), *green = column("green"), *blue = column("blue");
  const std::vector<float>*confidence = column("confidence"), *views = column("views");
  std::vector<FusedPoint> points(ply.vertex_count);
  for (size_t i = 0; i < points.size(); ++i) {
    FusedPoint& point = points[i];
    point.position = {(*x)[i], (*y)[i], (*z)[i]};
    if (nx && ny && nz) point.normal = {(*nx)[i], (*ny)[i], (*nz)[i]};
    if (!point.normal.allFinite()) throw InputError(path + ": point " + std::to_string(i) + " has a NaN normal");
    if (red && green && blue) {
      point.rgb = {static_cast<std::uint8_t>((*red)[i]), static_cast<std::uint8_t>((*green)[i]),
                   static_cast<std::uint8_t>((*blue)[i])};
    } else {
      point.rgb = {128, 128, 128};
    }
    point.confidence = confidence ? (*confidence)[i] : 1.0f;
    point.views = views ? static_cast<std::uint16_t>((*views)[i]) : 1;
  }
  return points;
}

}  // namespace hullmap
