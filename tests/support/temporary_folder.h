// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

namespace hullmap::testing_support {

// A test with a fresh folder of its own under /tmp (root_), removed after it.
class TemporaryFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char folder[] = "/tmp/hullmap-test-XXXXXX";
    ASSERT_NE(mkdtemp(folder), nullptr);
    root_ = folder;
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  std::filesystem::path root_;
};

}  // namespace hullmap::testing_support
