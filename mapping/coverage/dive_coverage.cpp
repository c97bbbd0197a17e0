// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/dive_coverage.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>

#include "core/atomic_file.h"
#include "core/elapsed.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/staging_folder.h"
#include "coverage/coverage_map.h"
#include "coverage/coverage_pictures.h"
#include "coverage/hull_description.h"
#include "coverage/image_footprints.h"
#include "coverage/surface_frame.h"
#include "dataset/frame_poses.h"
#include "dataset/fused_cloud.h"
#include "dataset/image_file.h"
#include "dataset/loaded_dive.h"
#include "geometry/mesh_ray_caster.h"

namespace hullmap {
namespace {

// A vertex further than this from the hull described cannot be on it: the
// poses are not in the hull's frame, or the file describes another ship.
constexpr double kHullToleranceM = 0.25;

// coverage_cells.png holds each cell's CellState times this: 0 no surface,
// 85 unseen, 170 seen, 255 seen well.
constexpr int kCellLevelStep = 85;

// The value below which `fraction` of the weight lies.
double weightedPercentile(std::vector<std::pair<double, double>> value_weight, double fraction) {
  if (value_weight.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(value_weight.begin(), value_weight.end());
  double total = 0;
  for (const auto& [value, weight] : value_weight) total += weight;
  double below = 0;
  for (const auto& [value, weight] : value_weight) {
    below += weight;
    if (below >= fraction * total) return value;
  }
  return value_weight.back().first;
}

// The areas a set of faces was seen over, by how well.
struct AreaTally {
  double area = 0, seen = 0, seen_2 = 0, seen_3 = 0, well = 0, well_2 = 0;
  double first_seen_s = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> gsd_m, angle_rad, views;  // value, area

  void add(const FaceCoverage& face, double face_area) {
    area += face_area;
    if (face.views == 0) return;
    seen += face_area;
    seen_2 += face.views >= 2 ? face_area : 0;
    seen_3 += face.views >= 3 ? face_area : 0;
    well += face.views_well >= 1 ? face_area : 0;
    well_2 += face.views_well >= 2 ? face_area : 0;
    first_seen_s = std::min(first_seen_s, face.first_seen_s);
    gsd_m.emplace_back(face.best_gsd_m, face_area);
    angle_rad.emplace_back(face.best_angle_rad, face_area);
    views.emplace_back(face.views, face_area);
  }

  nlohmann::json json() const {
    const auto finite = [](double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); };
    return {{"area_m2", area},
            {"area_seen_m2", seen},
            {"area_seen_2_views_m2", seen_2},
            {"area_seen_3_views_m2", seen_3},
            {"area_at_gsd_m2", well},
            {"area_at_gsd_2_views_m2", well_2},
            {"fraction_seen", area > 0 ? seen / area : 0.0},
            {"fraction_at_gsd", area > 0 ? well / area : 0.0},
            {"gsd_mm_median", finite(1000 * weightedPercentile(gsd_m, 0.5))},
            {"gsd_mm_p95", finite(1000 * weightedPercentile(gsd_m, 0.95))},
            {"angle_deg_median", finite(weightedPercentile(angle_rad, 0.5) * 180 / M_PI)},
            {"views_median", finite(weightedPercentile(views, 0.5))},
            {"first_seen_s", finite(first_seen_s)}};
  }
};

nlohmann::json gapsJson(const CoverageGaps& gaps, const SurfaceFrame& frame, size_t listed) {
  nlohmann::json list = nlohmann::json::array();
  const std::string along = std::string(frame.alongName()) + "_m", down = std::string(frame.downName()) + "_m";
  for (size_t g = 0; g < std::min(listed, gaps.gaps.size()); ++g) {
    const CoverageGap& gap = gaps.gaps[g];
    list.push_back({{"gap", gap.number},
                    {"area_m2", gap.area_m2},
                    {"centre", {{along, gap.centre.x()}, {down, gap.centre.y()}}},
                    {"inside", {{along, gap.inside.x()}, {down, gap.inside.y()}}},
                    {along, {gap.low.x(), gap.high.x()}},
                    {down, {gap.low.y(), gap.high.y()}},
                    {"area_imaged_m2", gap.area_imaged_m2},
                    {"region", gap.region},
                    {"region_name", frame.regionName(gap.region)}});
  }
  return list;
}

double gapsArea(const CoverageGaps& gaps) {
  double area = 0;
  for (const CoverageGap& gap : gaps.gaps) area += gap.area_m2;
  return area;
}

// The mesh's vertices' median distance from the hull described.
double medianDistanceFromHull(const TriangleMesh& mesh, const HullForm& hull) {
  std::vector<double> distances;
  for (size_t i = 0; i < mesh.positions.size(); i += std::max<size_t>(1, mesh.positions.size() / 10000)) {
    distances.push_back(std::abs(locateOnHull(hull, mesh.positions[i].cast<double>()).height));
  }
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return distances[distances.size() / 2];
}

// Where to look at the model from: the mean of the cameras' centres, and
// the middle of the mesh's bounding box (world frame).
nlohmann::json viewpoint(const TriangleMesh& mesh, const std::vector<FrameView>& views) {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  for (const FrameView& view : views) from += view.world_from_camera.translation / static_cast<double>(views.size());
  Eigen::Vector3f low = Eigen::Vector3f::Constant(INFINITY), high = Eigen::Vector3f::Constant(-INFINITY);
  for (const Eigen::Vector3f& p : mesh.positions) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const Eigen::Vector3d target = (0.5f * (low + high)).cast<double>();
  return {{"from", {from.x(), from.y(), from.z()}}, {"target", {target.x(), target.y(), target.z()}}};
}

}  // namespace

nlohmann::json coverDive(const DiveCoverageOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  StagingFolder staging(options.output);  // all or nothing, and an unwritable place found before the work
  const LoadedDive loaded = loadDive(options.dive);
  const std::vector<RigidTransform> poses = framePoses(loaded, options.poses);
  const TriangleMesh mesh = readTriangleMesh(options.mesh);
  const std::vector<FusedPoint> cloud = options.cloud.empty() ? std::vector<FusedPoint>{} : readFusedCloud(options.cloud);
  std::optional<HullDescription> hull;
  if (!options.hull.empty()) {
    hull = readHullDescription(options.hull);
    const double off = medianDistanceFromHull(mesh, hull->form);
    if (off > kHullToleranceM) {
      throw InputError(options.mesh + ": lies " + std::to_string(off) + " m (median) off the hull that " + options.hull +
                       " describes: are the poses in the hull's frame?");
    }
  }

  Progress progress("coverage: visibility, per face, map and gaps, pictures", 4);
  const auto visibility_start = std::chrono::steady_clock::now();
  const std::vector<FrameView> views = frameViews(loaded, poses);
  std::vector<double> view_time_s;
  for (const FrameView& view : views) view_time_s.push_back(loaded.dive.frames[view.frame].timestamp_s);
  const MeshRayCaster caster(mesh);
  FaceVisibilityOptions visibility;
  visibility.max_angle_rad = M_PI / 2;  // seen at any angle; the thresholds judge how well
  const std::vector<std::vector<FaceView>> visible = visibleViews(mesh, caster, views, visibility);
  const double seconds_visibility = secondsSince(visibility_start);
  progress.advance();

  const std::vector<FaceCoverage> coverage = faceCoverage(mesh, views, view_time_s, visible, options.thresholds);
  if (std::none_of(coverage.begin(), coverage.end(), [](const FaceCoverage& face) { return face.views > 0; })) {
    throw InputError(options.mesh + ": no view of " + options.poses + " sees any face of it: are the mesh and the " +
                     "poses from the same dive?");
  }
  const SurfaceFrame frame = hull ? SurfaceFrame::ofHull(*hull) : SurfaceFrame::unrolled(mesh);
  const std::vector<Eigen::Vector2d> surface = frame.locate(mesh);
  const std::vector<double> areas = unrolledFaceAreas(mesh, surface);
  const std::vector<double> relief_areas = mesh.faceAreas();
  AreaTally whole;
  std::map<int, AreaTally> regions;
  double relief_area = 0, relief_area_seen = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    whole.add(coverage[f], areas[f]);
    relief_area += relief_areas[f];
    relief_area_seen += coverage[f].views > 0 ? relief_areas[f] : 0;
    const auto& [a, b, c] = mesh.faces[f];
    const Eigen::Vector3d centroid =
        (mesh.positions[a].cast<double>() + mesh.positions[b].cast<double>() + mesh.positions[c].cast<double>()) / 3;
    regions[frame.regionAt(frame.locate(centroid))].add(coverage[f], areas[f]);
  }
  progress.advance();

  const std::vector<std::vector<Eigen::Vector2d>> footprints =
      hull ? imageFootprints(hull->form, views) : std::vector<std::vector<Eigen::Vector2d>>{};
  const CoverageMap map = unrollCoverage(mesh, coverage, surface, footprints, options.cell_m);
  const CoverageGaps unseen = findGaps(map, CellState::kSeen, frame);
  const CoverageGaps not_seen_well = findGaps(map, CellState::kSeenWell, frame);
  const CoverageGaps not_imaged = findGapsNotImaged(map, frame);
  progress.advance();

  std::vector<double> frame_time_s;
  for (const StereoFrame& stereo_frame : loaded.dive.frames) frame_time_s.push_back(stereo_frame.timestamp_s);
  const CoverageOverTime over_time = coverageOverTime(coverage, areas, frame_time_s);
  writeCoverageMapPng((staging.path() / "coverage_map.png").string(), map, unseen, not_seen_well, frame,
                      options.thresholds);
  writeImageFile(staging.path() / "coverage_cells.png", map.state * kCellLevelStep);
  writeGsdHistogramPng((staging.path() / "gsd_histogram.png").string(), coverage, areas, options.thresholds);
  writeCoverageOverTimePng((staging.path() / "coverage_over_time.png").string(), over_time, whole.area);
  progress.advance();
  progress.finish();

  nlohmann::json report = whole.json();
  report["format"] = "hullmap-coverage/1";
  report["dive"] = options.dive;
  report["poses"] = options.poses;
  report["mesh"] = options.mesh;
  report["hull"] = options.hull.empty() ? nlohmann::json() : nlohmann::json(options.hull);
  report["surface_frame"] = frame.hullKnown() ? "hull" : "unrolled";
  report["coordinates"] = {{"along", frame.alongName()}, {"down", frame.downName()}};
  report["surface_frame_parameters"] = frame.parameters();
  report["viewpoint"] = viewpoint(mesh, views);
  report["gsd_mm"] = 1000 * options.thresholds.gsd_m;
  report["max_angle_deg"] = options.thresholds.max_angle_rad * 180 / M_PI;
  report["relief_area_m2"] = relief_area;
  report["relief_area_seen_m2"] = relief_area_seen;
  report["views"] = views.size();
  report["faces"] = mesh.faces.size();
  report["faces_seen"] = std::count_if(coverage.begin(), coverage.end(), [](const FaceCoverage& f) { return f.views > 0; });
  std::optional<FoulingEstimate> fouling;
  if (!options.cloud.empty()) {
    fouling = estimateFouling(cloud, frame, options.fouling);
    report["fouling_estimate"] = {{"cloud", options.cloud},
                                  {"points", cloud.size()},
                                  {"paint_chromaticity", {fouling->paint_red, fouling->paint_green}},
                                  {"paint_brightness", fouling->paint_brightness},
                                  {"colour_distance", options.fouling.colour_distance},
                                  {"organism_tint", options.fouling.organism_tint},
                                  {"brighter_than_paint", options.fouling.brighter_than_paint},
                                  {"partly_seen_below", kRegionPartlySeen}};
  }
  nlohmann::json region_list = nlohmann::json::array();
  for (const auto& [region, tally] : regions) {
    nlohmann::json entry = tally.json();
    const std::optional<double> region_area = frame.regionArea(region);
    std::optional<double> fraction_seen;  // of the region's whole area, where it is known
    if (region_area && *region_area > 0) {
      // At most 1: faces that straddle a region's edge count on one side.
      fraction_seen = std::min(1.0, tally.seen / *region_area);
      entry["region_area_m2"] = *region_area;
      entry["region_fraction_seen"] = *fraction_seen;
    }
    if (fouling && fouling->regions.count(region)) {
      const RegionFouling& estimate = fouling->regions.at(region);
      entry["fouling_points"] = estimate.points;
      entry["macrofouling_cover_percent_estimate"] = estimate.coverPercent();
      entry["suggested_level_of_fouling"] = levelOfFoulingOfCover(estimate.coverPercent());
      entry["partly_seen"] = fraction_seen && *fraction_seen < kRegionPartlySeen;
    }
    entry["region"] = region;
    entry["name"] = frame.regionName(region);
    entry["niche_area"] = frame.isNicheArea(region);
    if (frame.hullKnown()) entry["part"] = frame.regionPart(region);
    region_list.push_back(entry);
  }
  report["regions"] = region_list;
  const std::string along = std::string(frame.alongName()) + "_m", down = std::string(frame.downName()) + "_m";
  const Eigen::Vector2d map_high = map.low + map.cell_m * Eigen::Vector2d(map.state.cols, map.state.rows);
  report["map"] = {{"cell_m", map.cell_m},
                   {along, {map.low.x(), map_high.x()}},
                   {down, {map.low.y(), map_high.y()}},
                   {"area_surveyed_m2", map.state.total() * map.cell_m * map.cell_m}};
  constexpr size_t kGapsListed = 100;
  report["gaps"] = gapsJson(unseen, frame, kGapsListed);
  report["gaps_count"] = unseen.gaps.size();
  report["gaps_area_m2"] = gapsArea(unseen);
  if (!map.imaged.empty()) {
    const double cell_area = map.cell_m * map.cell_m;
    report["area_imaged_m2"] = cv::countNonZero(map.imaged >= 1) * cell_area;
    report["area_imaged_2_views_m2"] = cv::countNonZero(map.imaged >= 2) * cell_area;
    report["area_imaged_outside_mesh_m2"] =
        cv::countNonZero((map.imaged >= 1) & (map.state == static_cast<unsigned char>(CellState::kNoSurface))) * cell_area;
    report["gaps_not_imaged"] = gapsJson(not_imaged, frame, kGapsListed);
    report["gaps_not_imaged_count"] = not_imaged.gaps.size();
    report["gaps_not_imaged_area_m2"] = gapsArea(not_imaged);
  }
  report["gaps_at_gsd"] = gapsJson(not_seen_well, frame, kGapsListed);
  report["gaps_at_gsd_count"] = not_seen_well.gaps.size();
  report["gaps_at_gsd_area_m2"] = gapsArea(not_seen_well);
  report["over_time"] = {{"time_s", over_time.time_s},
                         {"area_seen_m2", over_time.area_seen_m2},
                         {"area_at_gsd_m2", over_time.area_seen_well_m2}};
  report["pictures"] = {{"map", "coverage_map.png"},
                        {"cells", "coverage_cells.png"},
                        {"gsd_histogram", "gsd_histogram.png"},
                        {"over_time", "coverage_over_time.png"}};
  report["seconds_visibility"] = seconds_visibility;
  report["seconds"] = secondsSince(start);
  writeFileAtomically((staging.path() / "coverage.json").string(), report.dump(2) + "\n");
  staging.commit();
  return report;
}

}  // namespace hullmap
