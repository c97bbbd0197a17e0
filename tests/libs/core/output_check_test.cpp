// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/output_check.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "support/temporary_folder.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

class OutputCheck : public testing_support::TemporaryFolderTest {
 protected:
  std::string messageOf(const std::function<void()>& check) {
    try {
      check();
    } catch (const InputError& error) {
      return error.what();
    }
    return "(accepted)";
  }
};

TEST_F(OutputCheck, ANewFileMustNotExistAndItsFolderMustTakeFiles) {
  const std::string fresh = (root_ / "depth.tiff").string();
  EXPECT_EQ(messageOf([&] { checkNewFile(fresh); }), "(accepted)");
  EXPECT_TRUE(fs::is_empty(root_));  // the probe leaves nothing behind
  std::ofstream(fresh) << "x";
  EXPECT_EQ(messageOf([&] { checkNewFile(fresh); }), fresh + ": already exists");
  const std::string nowhere = (root_ / "nodir" / "k.ply").string();
  EXPECT_NE(messageOf([&] { checkNewFile(nowhere); }).find(nowhere + ": cannot be written"), std::string::npos);
  EXPECT_FALSE(fs::exists(root_ / "nodir"));
}

TEST_F(OutputCheck, AnOutputFolderIsMadeAndMustTakeFiles) {
  const std::string folder = (root_ / "a" / "b").string();
  EXPECT_EQ(messageOf([&] { prepareOutputFolder(folder); }), "(accepted)");
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_TRUE(fs::is_empty(folder));
  std::ofstream(root_ / "file") << "x";
  EXPECT_NE(messageOf([&] { prepareOutputFolder((root_ / "file").string()); }), "(accepted)");
  // /proc takes no new files, whoever runs the test (root included).
  EXPECT_NE(messageOf([] { prepareOutputFolder("/proc"); }).find("/proc: cannot be written"), std::string::npos);
}

}  // namespace
}  // namespace hullmap
