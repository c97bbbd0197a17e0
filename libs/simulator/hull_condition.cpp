// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_condition.h"

namespace hullmap {

std::vector<std::string> hullConditionNames() { return {"none", "normal"}; }

std::optional<HullCondition> hullConditionFromName(const std::string& name) {
  if (name == "none") return HullCondition::kFreshlyPainted;
  if (name == "normal") return HullCondition::kInService;
  return std::nullopt;
}

std::string hullConditionName(HullCondition condition) {
  return condition == HullCondition::kFreshlyPainted ? "none" : "normal";
}

}  // namespace hullmap
