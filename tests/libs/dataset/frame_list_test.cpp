// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/frame_list.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hullmap {
namespace {

TEST(FrameList, TakesAllNumbersAndRangesInOrderOnce) {
  EXPECT_EQ(parseFrameList("all", 3), (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(parseFrameList("7,0,2-4,3", 10), (std::vector<size_t>{0, 2, 3, 4, 7}));
  EXPECT_EQ(parseFrameList("9", 10), (std::vector<size_t>{9}));
}

TEST(FrameList, RefusesWhatTheDiveDoesNotHaveNamingTheList) {
  for (const char* bad : {"10", "3-1", "a", "1,,2", "-2", "1-", " 1", "", "1.5"}) {
    try {
      parseFrameList(bad, 10);
      ADD_FAILURE() << "took \"" << bad << "\"";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("frame list"), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace hullmap
