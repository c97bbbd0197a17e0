// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace hullmap {

// What the hull has been through since it was painted, as `simulate
// --fouling` names it:
// - none: freshly painted and not yet in service, the coating as the
//   painters left it (roller stipple, runs and sags) and nothing else: no
//   slime, no macrofouling, no wear, scratches, blisters or rust. The
//   hardest case for passive stereo, whose only texture is the paint's.
// - normal: a hull in service, its paint worn, scratched, blistered and
//   stained by rust below the welds, under slime and macrofouling.
enum class HullCondition { kFreshlyPainted, kInService };

std::vector<std::string> hullConditionNames();  // none, normal
std::optional<HullCondition> hullConditionFromName(const std::string& name);
std::string hullConditionName(HullCondition condition);

}  // namespace hullmap
