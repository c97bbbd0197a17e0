// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

namespace hullmap {

// A list of a dive's frames as a user types it: "all", or numbers and
// ranges separated by commas ("0,5,10-20"; a range includes both ends).
// Ascending, each frame once. InputError naming the list and the problem:
// a word that is not a number or range, a range that runs backwards, a
// frame the dive does not have (it has `frame_count`).
std::vector<size_t> parseFrameList(const std::string& text, size_t frame_count);

}  // namespace hullmap
