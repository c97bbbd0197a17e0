// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/image_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include "core/error.h"
#include "dataset/image_codecs.h"

namespace hullmap {
namespace {

// "img2" before "img10": digits compare as numbers, so that a frame rate
// gives frames named without zero padding their right times.
bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t end_i = i, end_j = j;
      while (end_i < a.size() && std::isdigit(static_cast<unsigned char>(a[end_i]))) ++end_i;
      while (end_j < b.size() && std::isdigit(static_cast<unsigned char>(b[end_j]))) ++end_j;
      const std::string digits_a = a.substr(i, end_i - i), digits_b = b.substr(j, end_j - j);
      const size_t zeros_a = digits_a.find_first_not_of('0'), zeros_b = digits_b.find_first_not_of('0');
      const std::string value_a = zeros_a == std::string::npos ? "" : digits_a.substr(zeros_a);
      const std::string value_b = zeros_b == std::string::npos ? "" : digits_b.substr(zeros_b);
      if (value_a.size() != value_b.size()) return value_a.size() < value_b.size();
      if (value_a != value_b) return value_a < value_b;
      i = end_i;
      j = end_j;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}


bool startsWith(const std::vector<unsigned char>& bytes, std::initializer_list<unsigned char> prefix) {
  return bytes.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), bytes.begin());
}

bool endsWith(const std::vector<unsigned char>& bytes, std::initializer_list<unsigned char> suffix) {
  return bytes.size() >= suffix.size() &&
         std::equal(suffix.begin(), suffix.end(), bytes.end() - static_cast<long>(suffix.size()));
}

}  // namespace

std::optional<cv::Mat> readImageFile(const std::string& path, std::string* problem) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *problem = errno == ENOENT ? "missing" : std::string("cannot be read: ") + std::strerror(errno);
    return std::nullopt;
  }
  // Read whole at once (a byte at a time, through stream iterators, took
  // 10 ms for a 2.4 MB frame).
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::vector<unsigned char> bytes(static_cast<size_t>(std::max<std::streamoff>(size, 0)));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) {
    *problem = "cannot be read";
    return std::nullopt;
  }
  if (bytes.empty()) {
    *problem = "empty file";
    return std::nullopt;
  }
  // PNG: an 8-byte signature, and the IEND chunk (empty, with its CRC) last.
  const bool png = startsWith(bytes, {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a});
  // JPEG: start-of-image FF D8, end-of-image FF D9.
  const bool jpeg = startsWith(bytes, {0xff, 0xd8});
  if (!png && !jpeg) {
    *problem = "not a PNG or JPEG file";
    return std::nullopt;
  }
  if (png && !endsWith(bytes, {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82})) {
    *problem = "truncated PNG (no IEND chunk at the end)";
    return std::nullopt;
  }
  // Some cameras pad a JPEG after its end-of-image marker with zero bytes.
  size_t end = bytes.size();
  while (jpeg && end > 0 && bytes[end - 1] == 0) --end;
  if (jpeg && !(end >= 2 && bytes[end - 2] == 0xff && bytes[end - 1] == 0xd9)) {
    *problem = "truncated JPEG (no end-of-image marker)";
    return std::nullopt;
  }
  cv::Mat image = png ? decodePng(bytes.data(), bytes.size(), *problem) : decodeJpeg(bytes.data(), end, *problem);
  if (image.empty()) return std::nullopt;
  return image;
}

ImageFileInfo imageInfoOf(const cv::Mat& image) {
  const int depth = image.depth() == CV_16U ? 16 : image.depth() == CV_8U ? 8 : 0;
  return ImageFileInfo{image.cols, image.rows, image.channels(), depth};
}

std::optional<ImageFileInfo> inspectImageFile(const std::string& path, std::string* problem) {
  const std::optional<cv::Mat> image = readImageFile(path, problem);
  if (!image) return std::nullopt;
  return imageInfoOf(*image);
}

std::vector<std::filesystem::path> listImageFiles(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(folder, error)) throw InputError(folder + ": not a folder");
  std::vector<fs::path> images;
  std::map<std::string, fs::path> by_stem;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
    if (!entry.is_regular_file() || (extension != ".png" && extension != ".jpg" && extension != ".jpeg")) {
      continue;
    }
    const auto [other, is_new] = by_stem.emplace(entry.path().stem().string(), entry.path());
    if (!is_new) {
      throw InputError(entry.path().string() + " and " + other->second.string() +
                       " share a name: which one is the frame?");
    }
    images.push_back(entry.path());
  }
  std::sort(images.begin(), images.end(), [](const fs::path& a, const fs::path& b) {
    return naturalLess(a.filename().string(), b.filename().string());
  });
  if (images.empty()) throw InputError(folder + ": no PNG or JPEG images");
  return images;
}


cv::Mat readImageFileOrThrow(const std::string& path) {
  std::string problem;
  std::optional<cv::Mat> image = readImageFile(path, &problem);
  if (!image) throw InputError(path + ": " + problem);
  return std::move(*image);
}

void writeImageFile(const std::filesystem::path& path, const cv::Mat& image, ExistingFile existing) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  std::string bytes;
  try {
    if (extension == ".png") {
      bytes = encodePng(image);
    } else if (extension == ".tiff" || extension == ".tif") {
      bytes = encodeTiff(image);
    } else {
      throw InputError("writes PNG (.png) or TIFF (.tiff) files");
    }
  } catch (const std::runtime_error& error) {
    throw RuntimeFailure(path.string() + ": cannot encode: " + error.what());
  }
  writeFileAtomically(path.string(), bytes, existing);
}

cv::Mat eightBitChannel(const cv::Mat& image, int bgr_index) {
  cv::Mat plane;
  if (image.channels() >= 3) {
    cv::extractChannel(image, plane, bgr_index);
  } else {
    plane = image;
  }
  if (plane.depth() == CV_16U) plane.convertTo(plane, CV_8U, 1.0 / 257);
  return plane;
}

}  // namespace hullmap
