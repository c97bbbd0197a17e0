// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/hull_description.h"

#include "core/atomic_file.h"
#include "core/json_field.h"

namespace hullmap {
namespace {

// A niche area's rectangle from its "x_m" and "s_m" pairs.
NicheArea nicheArea(const JsonField& field, const std::string& name) {
  const std::vector<double> x = field.required("x_m").numbers(2), s = field.required("s_m").numbers(2);
  if (!(x[0] < x[1]) || !(s[0] < s[1])) field.fail("x_m and s_m must each run from a lower to a higher value");
  return {name, x[0], x[1], s[0], s[1]};
}

}  // namespace

HullDescription readHullDescription(const std::string& path) {
  const nlohmann::json json = parseJsonStrictly(readFile(path), path);
  const JsonField root(json, "", path);
  const std::string format = root.required("format").string();
  const bool simulated = format == "hullmap-simulated-hull/1";
  if (!simulated && format != "hullmap-hull/1") {
    root.child("format").fail("must be hullmap-hull/1 or hullmap-simulated-hull/1, got " + format);
  }
  HullDescription hull;
  hull.form.length_m = root.required("length_m").positive();
  hull.form.half_beam_m = root.required("half_beam_m").positive();
  hull.form.draft_m = root.required("draft_m").positive();
  hull.form.bilge_radius_m = root.required("bilge_radius_m").positive();
  if (const std::string problem = hull.form.problem(); !problem.empty()) root.fail(problem);
  if (simulated && root.has("sea_chest")) hull.niche_areas.push_back(nicheArea(root.child("sea_chest"), "sea chest"));
  if (!simulated && root.has("niche_areas")) {
    const JsonField list = root.child("niche_areas");
    if (!list.value().is_array()) list.fail("must be an array");
    for (size_t i = 0; i < list.value().size(); ++i) {
      const JsonField area(list.value()[i], list.path() + "[" + std::to_string(i) + "]", path);
      area.expectObject({"name", "x_m", "s_m"});
      hull.niche_areas.push_back(nicheArea(area, area.required("name").string()));
    }
  }
  return hull;
}

}  // namespace hullmap
