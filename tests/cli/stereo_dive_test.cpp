// SPDX-License-Identifier: GPL-3.0-or-later
// stereo DIVE: resume that trusts only outputs that read back whole.
#include "stereo_dive.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "dataset/depth_map_file.h"
#include "dataset/image_file.h"
#include "support/temporary_folder.h"

namespace hullmap::cli {
namespace {

namespace fs = std::filesystem;

class OutputFolder : public testing_support::TemporaryFolderTest {
 protected:
  std::string stem(size_t frame) const { return depthMapStem(root_.string(), frame); }
  static void writeMap(const std::string& path, int width, int height) {
    writeImageFile(path, cv::Mat1f(height, width, 0.5f));
  }
};

TEST_F(OutputFolder, AFrameIsDoneOnlyWhenBothMapsReadBackWhole) {
  writeMap(stem(0) + ".tiff", 64, 48);
  writeMap(stem(0) + "_confidence.tiff", 64, 48);
  const std::vector<bool> done = framesDone(root_.string(), 2, 64, 48);
  EXPECT_TRUE(done[0]);
  EXPECT_FALSE(done[1]);
}

TEST_F(OutputFolder, FilesThatAreNoFinishedFrameAreNamedNotTrustedNorReplaced) {
  // A 5-byte text file with a depth map's name; a confidence map without
  // its depth map; a depth map of another size.
  writeMap(stem(0) + "_confidence.tiff", 64, 48);
  std::ofstream(stem(0) + ".tiff") << "hello";
  writeMap(stem(1) + "_confidence.tiff", 64, 48);
  writeMap(stem(2) + ".tiff", 32, 48);
  writeMap(stem(2) + "_confidence.tiff", 64, 48);
  std::string message;
  try {
    framesDone(root_.string(), 3, 64, 48);
  } catch (const InputError& error) {
    message = error.what();
  }
  for (const std::string& expected : {stem(0) + ".tiff: is not a TIFF file",
                                      stem(1) + "_confidence.tiff: exists without " + stem(1) + ".tiff",
                                      stem(2) + ".tiff: is 32x48, the rig's camera 64x48"}) {
    EXPECT_NE(message.find(expected), std::string::npos) << "expected '" << expected << "' in\n" << message;
  }
  EXPECT_EQ(fs::file_size(stem(0) + ".tiff"), 5u);
}

}  // namespace
}  // namespace hullmap::cli
