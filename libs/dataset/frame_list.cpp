// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/frame_list.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <sstream>

#include "core/error.h"

namespace hullmap {
namespace {

// A frame number: digits only (no sign, no spaces), nullopt otherwise.
std::optional<size_t> frameNumber(const std::string& word) {
  if (word.empty() || word.size() > 12) return std::nullopt;
  for (const char c : word) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
  }
  return std::stoull(word);
}

}  // namespace

std::vector<size_t> parseFrameList(const std::string& text, size_t frame_count) {
  std::vector<size_t> frames;
  if (text == "all") {
    for (size_t k = 0; k < frame_count; ++k) frames.push_back(k);
    return frames;
  }
  const auto refuse = [&](const std::string& why) {
    throw InputError("frame list \"" + text + "\": " + why + " (write \"all\" or numbers and ranges, as in 0,5,10-20)");
  };
  std::istringstream words(text);
  std::string word;
  while (std::getline(words, word, ',')) {
    const size_t dash = word.find('-');
    const std::optional<size_t> first = frameNumber(word.substr(0, dash));
    const std::optional<size_t> last = dash == std::string::npos ? first : frameNumber(word.substr(dash + 1));
    if (!first || !last) refuse("\"" + word + "\" is not a frame number or range");
    if (*last < *first) refuse("the range \"" + word + "\" runs backwards");
    if (*last >= frame_count) {
      refuse("the dive has frames 0 to " + std::to_string(frame_count - 1) + ", not " + std::to_string(*last));
    }
    for (size_t k = *first; k <= *last; ++k) frames.push_back(k);
  }
  if (frames.empty()) refuse("no frame");
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

}  // namespace hullmap
