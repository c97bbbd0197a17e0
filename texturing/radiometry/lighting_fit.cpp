// SPDX-License-Identifier: GPL-3.0-or-later
#include "radiometry/lighting_fit.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/robust_statistics.h"
#include "restoration/channel_sampling.h"

namespace hullmap {
namespace {

constexpr int kUnknowns = 7;  // beta; a1 a2 a3 of the right camera; a1 a2 a3 of the left
constexpr double kSigmaFloor = 0.01;  // of log brightness

using Coefficients = Eigen::Matrix<double, kUnknowns, 1>;

// One face seen by one view: its distance from the camera and place in the
// image, and per channel its log brightness less the known terms (NaN
// where that channel's brightness is not used). A dive's mesh at full
// resolution is seen a few tens of million times: each sighting is kept
// once for the three channels, its regressors worked out when needed.
struct Sighting {
  std::uint32_t face, view;
  bool left;
  double distance, rho2;
  std::array<double, 3> value;

  // The regressors of the log brightness: -2 r, and rho^2, rho^4, rho^6
  // in the columns of the sighting's camera.
  Coefficients regressors() const {
    Coefficients x = Coefficients::Zero();
    x[0] = -2 * distance;
    const int first = left ? 4 : 1;
    x[first] = rho2;
    x[first + 1] = rho2 * rho2;
    x[first + 2] = rho2 * rho2 * rho2;
    return x;
  }
};

// The sightings with a brightness in one channel, as that channel's
// observations, in the sightings' order.
class ChannelObservations {
 public:
  ChannelObservations(const std::vector<Sighting>& sightings, int bgr) : sightings_(sightings), bgr_(bgr) {
    for (std::uint32_t i = 0; i < sightings.size(); ++i) {
      if (!std::isnan(sightings[i].value[bgr])) of_channel_.push_back(i);
    }
  }
  size_t size() const { return of_channel_.size(); }
  bool empty() const { return of_channel_.empty(); }
  std::uint32_t face(size_t i) const { return sightings_[of_channel_[i]].face; }
  std::uint32_t view(size_t i) const { return sightings_[of_channel_[i]].view; }
  double value(size_t i) const { return sightings_[of_channel_[i]].value[bgr_]; }
  Coefficients regressors(size_t i) const { return sightings_[of_channel_[i]].regressors(); }

 private:
  const std::vector<Sighting>& sightings_;
  int bgr_;
  std::vector<std::uint32_t> of_channel_;
};

// The face's brightness in a channel: the mean of the 5 x 5 pixels round
// each point's projection in that channel, as a stored value; nullopt
// where one leaves the image.
std::optional<double> meanAround(const cv::Mat3b& image, const CameraModel& camera,
                                 const std::array<Eigen::Vector3d, 4>& points, int bgr) {
  double sum = 0;
  for (const Eigen::Vector3d& point : points) {
    const std::optional<Eigen::Vector2d> pixel = camera.project(point, channelOfBgr(bgr));
    if (!pixel) return std::nullopt;
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const std::optional<float> value = bilinearSample(image, pixel->x() + dx, pixel->y() + dy, bgr);
        if (!value) return std::nullopt;
        sum += *value;
      }
    }
  }
  return sum / (25 * points.size());
}

struct WithinFacesSolution {
  Coefficients coefficients = Coefficients::Zero();
  double attenuation_standard_error_per_m = 0;
  double independent_distance_spread_m = 0;
};

// The fixed-effects least squares over the observations `use` keeps:
// each face's observations less their mean, then the normal equations.
// Beside the solution, how well the data pin beta down: its standard
// error, robust to errors shared by a face's views (the sandwich
// estimator clustered by face; Cameron and Miller 2015), and the spread
// of the views' distances that their pixels' positions do not explain
// (the rms residual of r regressed on the flat fields' terms within
// faces): where the camera holds one stand-off, a face's distance in a
// view follows from where it lies in the image, and beta cannot be told
// from the flat field.
WithinFacesSolution solveWithinFaces(const ChannelObservations& observations, const std::vector<bool>& use,
                                     size_t faces) {
  std::vector<Coefficients> mean_x(faces, Coefficients::Zero());
  std::vector<double> mean_y(faces, 0);
  std::vector<int> count(faces, 0);
  for (size_t i = 0; i < observations.size(); ++i) {
    if (!use[i]) continue;
    mean_x[observations.face(i)] += observations.regressors(i);
    mean_y[observations.face(i)] += observations.value(i);
    ++count[observations.face(i)];
  }
  for (size_t f = 0; f < faces; ++f) {
    if (count[f] == 0) continue;
    mean_x[f] /= count[f];
    mean_y[f] /= count[f];
  }
  const auto within = [&](size_t i) { return use[i] && count[observations.face(i)] >= 2; };
  Eigen::Matrix<double, kUnknowns, kUnknowns> normal = Eigen::Matrix<double, kUnknowns, kUnknowns>::Zero();
  Coefficients right = Coefficients::Zero();
  long used = 0;
  for (size_t i = 0; i < observations.size(); ++i) {
    if (!within(i)) continue;
    const std::uint32_t f = observations.face(i);
    const Coefficients x = observations.regressors(i) - mean_x[f];
    normal += x * x.transpose();
    right += x * (observations.value(i) - mean_y[f]);
    ++used;
  }
  // A camera no face was seen by twice leaves its flat field unknown: a
  // whisper of ridge keeps it at zero.
  normal += 1e-9 * Eigen::Matrix<double, kUnknowns, kUnknowns>::Identity();
  const Eigen::LDLT<Eigen::Matrix<double, kUnknowns, kUnknowns>> factored = normal.ldlt();
  WithinFacesSolution solution;
  solution.coefficients = factored.solve(right);
  if (used == 0) return solution;
  const Eigen::Matrix<double, kUnknowns, kUnknowns> inverse =
      factored.solve(Eigen::Matrix<double, kUnknowns, kUnknowns>::Identity());
  // 1 / inverse(0, 0) is the residual sum of squares of the -2 r column
  // regressed on the others.
  solution.independent_distance_spread_m = 0.5 * std::sqrt(1 / inverse(0, 0) / used);
  std::vector<Coefficients> score(faces, Coefficients::Zero());
  for (size_t i = 0; i < observations.size(); ++i) {
    if (!within(i)) continue;
    const std::uint32_t f = observations.face(i);
    const Coefficients x = observations.regressors(i) - mean_x[f];
    score[f] += x * (observations.value(i) - mean_y[f] - x.dot(solution.coefficients));
  }
  Eigen::Matrix<double, kUnknowns, kUnknowns> meat = Eigen::Matrix<double, kUnknowns, kUnknowns>::Zero();
  for (const Coefficients& g : score) meat += g * g.transpose();
  solution.attenuation_standard_error_per_m = std::sqrt((inverse * meat * inverse)(0, 0));
  return solution;
}

// Each observation's residual from the fit, less its face's median
// residual: the face's own albedo, as the views that agree show it (a
// mean would let one view of a fish pull the face's other views off too).
std::vector<double> withinResiduals(const ChannelObservations& observations, const std::vector<bool>& use,
                                    size_t faces, const Coefficients& fit) {
  std::vector<double> residual(observations.size());
  std::vector<std::vector<double>> of_face(faces);
  for (size_t i = 0; i < observations.size(); ++i) {
    residual[i] = observations.value(i) - observations.regressors(i).dot(fit);
    if (use[i]) of_face[observations.face(i)].push_back(residual[i]);
  }
  std::vector<double> centre(faces, 0);
  for (size_t f = 0; f < faces; ++f) {
    if (!of_face[f].empty()) centre[f] = median(std::move(of_face[f]));
  }
  for (size_t i = 0; i < observations.size(); ++i) residual[i] -= centre[observations.face(i)];
  return residual;
}

}  // namespace

LightingFit fitLighting(const TriangleMesh& mesh, const std::vector<FrameView>& views,
                        const std::vector<std::vector<FaceView>>& visible,
                        const std::function<cv::Mat3b(size_t)>& image_of) {
  std::vector<std::vector<std::uint32_t>> faces_of_view(views.size());
  for (std::uint32_t f = 0; f < visible.size(); ++f) {
    for (const FaceView& seen : visible[f]) faces_of_view[seen.view].push_back(f);
  }
  // Per view: its sightings of faces.
  std::vector<std::vector<Sighting>> of_view(views.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long v = 0; v < static_cast<long>(views.size()); ++v) {
    if (faces_of_view[v].empty()) continue;
    const FrameView& view = views[v];
    const cv::Mat3b image = image_of(static_cast<size_t>(v));
    const ImageSize& size = view.camera->imageSize();
    for (const std::uint32_t f : faces_of_view[v]) {
      const auto& [a, b, c] = mesh.faces[f];
      const Eigen::Vector3d pa = mesh.positions[a].cast<double>(), pb = mesh.positions[b].cast<double>(),
                            pc = mesh.positions[c].cast<double>();
      const Eigen::Vector3d centroid = (pa + pb + pc) / 3;
      const Eigen::Vector3d point = view.camera_from_world * centroid;
      std::array<Eigen::Vector3d, 4> points = {point, {}, {}, {}};
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d& corner = i == 0 ? pa : i == 1 ? pb : pc;
        points[1 + i] = view.camera_from_world * (centroid + (2.0 / 3.0) * (corner - centroid));
      }
      const Eigen::Vector3d normal = view.camera_from_world.rotation * (pb - pa).cross(pc - pa);
      const double r = point.norm(), cos_incidence = cosOfIncidence(normal, point);
      const std::optional<Eigen::Vector2d> green = view.camera->project(point, Channel::kGreen);
      if (!green || !(cos_incidence > 0.05)) continue;
      Sighting sighting{f, static_cast<std::uint32_t>(v), view.left, r, std::pow(radialPosition(*green, size), 2), {}};
      for (int bgr = 0; bgr < 3; ++bgr) {
        const std::optional<double> stored = meanAround(image, *view.camera, points, bgr);
        sighting.value[bgr] = !stored || *stored < 8 || *stored > 245
                                  ? NAN
                                  : std::log(linearIntensity(*stored)) - std::log(cos_incidence) + 2 * std::log(r);
      }
      of_view[v].push_back(sighting);
    }
  }

  std::vector<Sighting> sightings;
  size_t total = 0;
  for (const std::vector<Sighting>& of_one_view : of_view) total += of_one_view.size();
  sightings.reserve(total);
  for (std::vector<Sighting>& of_one_view : of_view) {
    sightings.insert(sightings.end(), of_one_view.begin(), of_one_view.end());
    std::vector<Sighting>().swap(of_one_view);
  }
  LightingFit fit;
  std::vector<double> distances(sightings.size());
  for (size_t i = 0; i < sightings.size(); ++i) distances[i] = sightings[i].distance;
  if (!distances.empty()) {
    std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
    fit.model.reference_distance_m = distances[distances.size() / 2];
  }
  fit.faces = std::count_if(visible.begin(), visible.end(),
                            [](const std::vector<FaceView>& seen) { return seen.size() >= 2; });
  for (int bgr = 0; bgr < 3; ++bgr) {
    const ChannelObservations observations(sightings, bgr);
    if (observations.empty()) continue;
    std::vector<bool> use(observations.size(), true);
    WithinFacesSolution solution = solveWithinFaces(observations, use, mesh.faces.size());
    // Second pass: without the observations far off the first.
    std::vector<double> residual = withinResiduals(observations, use, mesh.faces.size(), solution.coefficients);
    std::vector<int> seen(mesh.faces.size(), 0);
    for (size_t i = 0; i < observations.size(); ++i) ++seen[observations.face(i)];
    // The robust deviation over the faces seen twice or more (a face seen
    // once is its own median, and would pull it to zero), with a floor:
    // 8-bit images resolve brightness to about 1 %, and clean images must
    // not lose their observations.
    std::vector<double> magnitude;
    for (size_t i = 0; i < residual.size(); ++i) {
      if (seen[observations.face(i)] >= 2) magnitude.push_back(std::abs(residual[i]));
    }
    if (magnitude.empty()) continue;
    const double sigma = std::max(1.4826 * median(magnitude), kSigmaFloor);
    std::vector<int> agreeing(mesh.faces.size(), 0);
    for (size_t i = 0; i < residual.size(); ++i) {
      use[i] = std::abs(residual[i]) <= 3 * sigma;
      fit.outliers += !use[i];
      agreeing[observations.face(i)] += use[i];
    }
    // A view disagrees with a face's others only where two or more of them
    // agree with each other: two views apart say nothing of which is wrong.
    for (size_t i = 0; i < residual.size(); ++i) {
      if (!use[i] && agreeing[observations.face(i)] >= 2) {
        fit.disagreeing.emplace_back(observations.face(i), observations.view(i));
      }
    }
    solution = solveWithinFaces(observations, use, mesh.faces.size());
    residual = withinResiduals(observations, use, mesh.faces.size(), solution.coefficients);
    double squares = 0;
    long used = 0;
    for (size_t i = 0; i < residual.size(); ++i) {
      if (!use[i]) continue;
      squares += residual[i] * residual[i];
      ++used;
    }
    fit.observations += used;
    fit.residual_rms[bgr] = used ? std::sqrt(squares / used) : 0;
    fit.model.attenuation_per_m[bgr] = solution.coefficients[0];
    fit.attenuation_standard_error_per_m[bgr] = solution.attenuation_standard_error_per_m;
    fit.independent_distance_spread_m[bgr] = solution.independent_distance_spread_m;
    fit.attenuation_identified[bgr] = solution.independent_distance_spread_m >= kIdentifyingDistanceSpread;
    for (int k = 0; k < 3; ++k) {
      fit.model.flat_field[0][bgr][k] = solution.coefficients[1 + k];
      fit.model.flat_field[1][bgr][k] = solution.coefficients[4 + k];
    }
  }
  // Each disagreeing view once, though several channels left it out.
  std::sort(fit.disagreeing.begin(), fit.disagreeing.end());
  fit.disagreeing.erase(std::unique(fit.disagreeing.begin(), fit.disagreeing.end()), fit.disagreeing.end());
  return fit;
}

}  // namespace hullmap
