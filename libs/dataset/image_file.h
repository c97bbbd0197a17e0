// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.h"

namespace hullmap {

// What a dive needs to know of an image file before using it.
struct ImageFileInfo {
  int width = 0, height = 0;
  int channels = 0;
  int bit_depth = 0;  // 8 or 16
};

// The shape of a decoded image (bit depth 0 for samples neither 8 nor 16 bit).
ImageFileInfo imageInfoOf(const cv::Mat& image);

// Reads and fully decodes a PNG or JPEG file. Returns the image's shape, or
// the reason it cannot be used in `problem`: missing, unreadable, not a PNG
// or JPEG, truncated (PNG without its IEND chunk, JPEG without its
// end-of-image marker; decoders often return a half-grey image for those
// instead of failing), or undecodable.
std::optional<ImageFileInfo> inspectImageFile(const std::string& path, std::string* problem);
// The same checks, and the decoded image as it is in the file (depth and channels unchanged).
std::optional<cv::Mat> readImageFile(const std::string& path, std::string* problem);
// The same, throwing InputError "PATH: problem" where it cannot be used.
cv::Mat readImageFileOrThrow(const std::string& path);

// Encodes an image in the format its extension names (PNG, TIFF, ...) and
// writes it atomically (core/atomic_file.h).
void writeImageFile(const std::filesystem::path& path, const cv::Mat& image,
                    ExistingFile existing = ExistingFile::kReplace);

// One channel of an image as 8 bits: `bgr_index` in OpenCV's order (0
// blue, 1 green, 2 red) of a colour image, a grey image as it is; 16-bit
// samples scaled down.
cv::Mat eightBitChannel(const cv::Mat& image, int bgr_index);

// The PNG and JPEG files in a folder, in natural order of their names
// ("img2" before "img10"). Throws InputError if the folder is missing, holds
// none, or holds two with one name (a.png and a.jpg: which is the frame?).
std::vector<std::filesystem::path> listImageFiles(const std::string& folder);

}  // namespace hullmap
