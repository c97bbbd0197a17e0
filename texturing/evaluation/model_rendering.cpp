// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/model_rendering.h"

#include <cmath>

#include "atlas/page_sampling.h"
#include "restoration/channel_sampling.h"

namespace hullmap {
namespace {

// The barycentric coordinates of `point` (on the triangle's plane) in triangle a, b, c.
Eigen::Vector3f barycentric(const Eigen::Vector3f& point, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                            const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = point - a;
  const float d00 = ab.dot(ab), d01 = ab.dot(ac), d11 = ac.dot(ac), d20 = ap.dot(ab), d21 = ap.dot(ac);
  const float denominator = d00 * d11 - d01 * d01;
  const float v = (d11 * d20 - d01 * d21) / denominator, w = (d00 * d21 - d01 * d20) / denominator;
  return {1 - v - w, v, w};
}

}  // namespace

RenderedModel renderModel(const TexturedMesh& model, const WeldedModel& welded, const MeshRayCaster& caster,
                          const PixelRays& green_rays, const RigidTransform& world_from_camera) {
  RenderedModel rendered;
  rendered.colour = cv::Mat3b(green_rays.height(), green_rays.width(), cv::Vec3b(0, 0, 0));
  rendered.covered = cv::Mat1b(green_rays.height(), green_rays.width(), uchar{0});
  rendered.surface = cv::Mat3f(green_rays.height(), green_rays.width(), cv::Vec3f(NAN, NAN, NAN));
  rendered.face = cv::Mat1i(green_rays.height(), green_rays.width(), -1);
  const Eigen::Matrix3f rotation = world_from_camera.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f translation = world_from_camera.translation.cast<float>();
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < green_rays.height(); ++v) {
    for (int u = 0; u < green_rays.width(); ++u) {
      const std::optional<PixelRays::FloatRay> ray = green_rays.ray(u, v);
      if (!ray) continue;
      const Eigen::Vector3f origin = rotation * ray->origin + translation, direction = rotation * ray->direction;
      const std::optional<MeshRayCaster::Hit> hit = caster.firstHit(origin, direction);
      if (!hit) continue;
      const Eigen::Vector3f in_camera = ray->origin + hit->distance * ray->direction;
      rendered.surface(v, u) = cv::Vec3f(in_camera.x(), in_camera.y(), in_camera.z());
      rendered.face(v, u) = static_cast<int>(hit->face);
      const int page = welded.page[hit->face];
      if (page == WeldedModel::kUntextured) continue;
      const auto& corners = welded.mesh.faces[hit->face];
      const Eigen::Vector3f bary =
          barycentric(origin + hit->distance * direction, welded.mesh.positions[corners[0]],
                      welded.mesh.positions[corners[1]], welded.mesh.positions[corners[2]]);
      const TexturePage& texture = model.pages[page];
      const std::optional<Eigen::Vector3f> colour =
          pageColourAt(texture.image, uvAt(texture, welded.face_in_page[hit->face], bary));
      if (!colour) continue;
      rendered.colour(v, u) = cv::Vec3b(toByte((*colour)[0]), toByte((*colour)[1]), toByte((*colour)[2]));
      rendered.covered(v, u) = 255;
    }
  }
  return rendered;
}

}  // namespace hullmap
