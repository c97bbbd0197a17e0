// SPDX-License-Identifier: GPL-3.0-or-later
// TIFF through libtiff, reading from and writing to memory (the files are
// written atomically by the caller) through its client interface.
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/error.h"
#include "dataset/image_codecs.h"

namespace hullmap {
namespace {

// The bytes of a TIFF being read or written, and where libtiff is in them.
struct MemoryFile {
  const unsigned char* source = nullptr;  // reading
  std::string* sink = nullptr;            // writing
  size_t size = 0, offset = 0;
  std::string error;  // libtiff's first complaint
};

tmsize_t readBytes(thandle_t handle, void* out, tmsize_t count) {
  auto* file = static_cast<MemoryFile*>(handle);
  const size_t available = file->offset < file->size ? file->size - file->offset : 0;
  const size_t n = std::min(static_cast<size_t>(count), available);
  const unsigned char* from = file->source ? file->source : reinterpret_cast<const unsigned char*>(file->sink->data());
  std::memcpy(out, from + file->offset, n);
  file->offset += n;
  return static_cast<tmsize_t>(n);
}

tmsize_t writeBytes(thandle_t handle, void* data, tmsize_t count) {
  auto* file = static_cast<MemoryFile*>(handle);
  if (!file->sink) return 0;
  const size_t end = file->offset + static_cast<size_t>(count);
  if (end > file->sink->size()) file->sink->resize(end);
  std::memcpy(file->sink->data() + file->offset, data, static_cast<size_t>(count));
  file->offset = end;
  file->size = std::max(file->size, end);
  return count;
}

toff_t seekTo(thandle_t handle, toff_t offset, int whence) {
  auto* file = static_cast<MemoryFile*>(handle);
  const size_t base = whence == SEEK_CUR ? file->offset : whence == SEEK_END ? file->size : 0;
  file->offset = base + static_cast<size_t>(offset);
  return file->offset;
}

int closeNothing(thandle_t) { return 0; }
toff_t sizeOf(thandle_t handle) { return static_cast<MemoryFile*>(handle)->size; }
int mapNothing(thandle_t, void**, toff_t*) { return 0; }
void unmapNothing(thandle_t, void*, toff_t) {}

int recordError(TIFF*, void* user_data, const char*, const char* format, va_list arguments) {
  auto* file = static_cast<MemoryFile*>(user_data);
  if (file->error.empty()) {
    char message[512];
    std::vsnprintf(message, sizeof message, format, arguments);
    file->error = message;
  }
  return 1;  // handled: nothing printed
}
int ignoreWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct CloseTiff {
  void operator()(TIFF* tiff) const { TIFFClose(tiff); }
};
struct FreeOptions {
  void operator()(TIFFOpenOptions* options) const { TIFFOpenOptionsFree(options); }
};

std::unique_ptr<TIFF, CloseTiff> openInMemory(MemoryFile& file, const char* mode) {
  const std::unique_ptr<TIFFOpenOptions, FreeOptions> options(TIFFOpenOptionsAlloc());
  TIFFOpenOptionsSetErrorHandlerExtR(options.get(), recordError, &file);
  TIFFOpenOptionsSetWarningHandlerExtR(options.get(), ignoreWarning, &file);
  return std::unique_ptr<TIFF, CloseTiff>(TIFFClientOpenExt("TIFF", mode, &file, readBytes, writeBytes, seekTo,
                                                            closeNothing, sizeOf, mapNothing, unmapNothing,
                                                            options.get()));
}

// The OpenCV depth of a one-channel sample format, or -1.
int matDepthOf(uint16_t format, uint16_t bits) {
  if (format == SAMPLEFORMAT_IEEEFP && bits == 32) return CV_32F;
  if (format == SAMPLEFORMAT_UINT && bits == 8) return CV_8U;
  if (format == SAMPLEFORMAT_UINT && bits == 16) return CV_16U;
  return -1;
}

}  // namespace

cv::Mat decodeTiff(const unsigned char* bytes, size_t size, std::string& problem) {
  MemoryFile file;
  file.source = bytes;
  file.size = size;
  const std::unique_ptr<TIFF, CloseTiff> tiff = openInMemory(file, "rm");
  if (!tiff) {
    problem = "cannot be decoded: " + file.error;
    return {};
  }
  uint32_t width = 0, height = 0;
  uint16_t channels = 1, bits = 1, format = SAMPLEFORMAT_UINT;
  TIFFGetField(tiff.get(), TIFFTAG_IMAGEWIDTH, &width);
  TIFFGetField(tiff.get(), TIFFTAG_IMAGELENGTH, &height);
  TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_SAMPLESPERPIXEL, &channels);
  TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_SAMPLEFORMAT, &format);
  const int depth = matDepthOf(format, bits);
  if (channels != 1 || depth < 0) {
    problem = "is not a one-channel 8-bit, 16-bit or float32 image (" + std::to_string(channels) + " channels of " +
              std::to_string(bits) + " bits)";
    return {};
  }
  if (TIFFIsTiled(tiff.get())) {
    problem = "is a tiled TIFF; maps are read in strips";
    return {};
  }
  if (width == 0 || height == 0 || width > (1u << 24) || height > (1u << 24)) {
    problem = "is " + std::to_string(width) + " x " + std::to_string(height) + " px";
    return {};
  }
  cv::Mat image(static_cast<int>(height), static_cast<int>(width), CV_MAKETYPE(depth, 1));
  for (uint32_t y = 0; y < height; ++y) {
    if (TIFFReadScanline(tiff.get(), image.ptr(static_cast<int>(y)), y) < 0) {
      problem = "is not a whole TIFF image: " + (file.error.empty() ? "row " + std::to_string(y) : file.error);
      return {};
    }
  }
  return image;
}

std::string encodeTiff(const cv::Mat& image) {
  if (image.channels() != 1 || (image.depth() != CV_8U && image.depth() != CV_16U && image.depth() != CV_32F) ||
      image.empty()) {
    throw InputError("TIFF maps are one-channel 8-bit, 16-bit or float32 images");
  }
  std::string out;
  out.reserve(image.total() * image.elemSize() + 4096);  // the samples and the directory: written without a copy
  MemoryFile file;
  file.sink = &out;
  {
    const std::unique_ptr<TIFF, CloseTiff> tiff = openInMemory(file, "w");
    if (!tiff) throw RuntimeFailure("TIFF encoding failed: " + file.error);
    const uint16_t bits = static_cast<uint16_t>(8 * image.elemSize());
    // Strips of about 64 KB, as libtiff's documentation advises.
    const auto rows_per_strip = static_cast<uint32_t>(std::max<size_t>(1, (64 << 10) / (image.cols * image.elemSize())));
    TIFFSetField(tiff.get(), TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(image.cols));
    TIFFSetField(tiff.get(), TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(image.rows));
    TIFFSetField(tiff.get(), TIFFTAG_SAMPLESPERPIXEL, static_cast<uint16_t>(1));
    TIFFSetField(tiff.get(), TIFFTAG_BITSPERSAMPLE, bits);
    TIFFSetField(tiff.get(), TIFFTAG_SAMPLEFORMAT,
                 static_cast<uint16_t>(image.depth() == CV_32F ? SAMPLEFORMAT_IEEEFP : SAMPLEFORMAT_UINT));
    TIFFSetField(tiff.get(), TIFFTAG_PHOTOMETRIC, static_cast<uint16_t>(PHOTOMETRIC_MINISBLACK));
    TIFFSetField(tiff.get(), TIFFTAG_PLANARCONFIG, static_cast<uint16_t>(PLANARCONFIG_CONTIG));
    TIFFSetField(tiff.get(), TIFFTAG_COMPRESSION, static_cast<uint16_t>(COMPRESSION_NONE));
    TIFFSetField(tiff.get(), TIFFTAG_ROWSPERSTRIP, rows_per_strip);
    for (int y = 0; y < image.rows; ++y) {
      if (TIFFWriteScanline(tiff.get(), const_cast<uchar*>(image.ptr(y)), static_cast<uint32_t>(y)) < 0) {
        throw RuntimeFailure("TIFF encoding failed: " + file.error);
      }
    }
  }  // closing it writes the directory
  if (!file.error.empty()) throw RuntimeFailure("TIFF encoding failed: " + file.error);
  out.resize(file.size);
  return out;
}

}  // namespace hullmap
