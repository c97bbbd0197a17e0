// SPDX-License-Identifier: GPL-3.0-or-later
// PNG through libpng's classic interface: its simplified one converts
// 16-bit samples to linear light, which would change the camera's values.
#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "dataset/image_codecs.h"

namespace hullmap {
namespace {

// libpng reports errors through a callback that must not return; it
// jumps back to the setjmp in the function that called libpng, whose
// frame holds nothing with a destructor to skip.
struct PngMessages {
  std::string error;
};

void recordError(png_structp png, png_const_charp message) {
  static_cast<PngMessages*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);
}
void ignoreWarning(png_structp, png_const_charp) {}  // a warning leaves the image whole

struct ByteSource {
  const unsigned char* bytes;
  size_t size, offset;
};

void readFromBytes(png_structp png, png_bytep out, png_size_t count) {
  auto* source = static_cast<ByteSource*>(png_get_io_ptr(png));
  if (count > source->size - source->offset) png_error(png, "the file ends inside the image");
  std::memcpy(out, source->bytes + source->offset, count);
  source->offset += count;
}

void appendToString(png_structp png, png_bytep data, png_size_t count) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), count);
}
void flushNothing(png_structp) {}

// The decoding itself, into `image`, with the row pointers in `rows`
// (allocated by the caller: nothing here may own memory when libpng jumps).
bool decodeInto(const unsigned char* bytes, size_t size, cv::Mat& image, std::vector<png_bytep>& rows,
                PngMessages& messages) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &messages, recordError, ignoreWarning);
  if (!png) {
    messages.error = "out of memory";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  ByteSource source{bytes, size, 0};
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (!info) png_error(png, "out of memory");
  png_set_read_fn(png, &source, readFromBytes);
  // Images as large as a camera's, not the decompression bombs the default
  // limits guard against in a browser: up to 2^24 px a side.
  png_set_user_limits(png, 1 << 24, 1 << 24);
  png_read_info(png, info);
  const int colour = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (colour == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  if (depth == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_set_bgr(png);                    // OpenCV's order
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  const int out_depth = png_get_bit_depth(png, info) == 16 ? CV_16U : CV_8U;
  image.create(static_cast<int>(png_get_image_height(png, info)), static_cast<int>(png_get_image_width(png, info)),
               CV_MAKETYPE(out_depth, channels));
  rows.resize(image.rows);
  for (int y = 0; y < image.rows; ++y) rows[y] = image.ptr(y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

bool encodeInto(const cv::Mat& image, PngContent content, std::string& out, std::vector<png_bytep>& rows,
                PngMessages& messages) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &messages, recordError, ignoreWarning);
  if (!png) {
    messages.error = "out of memory";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (!info) png_error(png, "out of memory");
  png_set_write_fn(png, &out, appendToString, flushNothing);
  const int channels = image.channels();
  const int colour = channels == 1 ? PNG_COLOR_TYPE_GRAY : channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA;
  const int depth = image.depth() == CV_16U ? 16 : 8;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), depth, colour,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);
  if (content == PngContent::kPhotograph) {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
    png_set_compression_strategy(png, Z_RLE);
  } else {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  }
  png_write_info(png, info);
  if (depth == 16) png_set_swap(png);
  if (channels >= 3) png_set_bgr(png);
  rows.resize(image.rows);
  for (int y = 0; y < image.rows; ++y) rows[y] = const_cast<png_bytep>(image.ptr(y));  // libpng only reads them
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

cv::Mat decodePng(const unsigned char* bytes, size_t size, std::string& problem) {
  cv::Mat image;
  std::vector<png_bytep> rows;
  PngMessages messages;
  if (!decodeInto(bytes, size, image, rows, messages)) {
    problem = "cannot be decoded: " + messages.error;
    return {};
  }
  return image;
}

std::string encodePng(const cv::Mat& image, PngContent content) {
  const int channels = image.channels();
  if ((image.depth() != CV_8U && image.depth() != CV_16U) || (channels != 1 && channels != 3 && channels != 4) ||
      image.empty()) {
    throw InputError("PNG holds 8 or 16-bit images with 1, 3 or 4 channels");
  }
  std::string out;
  out.reserve(image.total() * image.elemSize() / 2);  // a guess at the compressed size, to grow by few copies
  std::vector<png_bytep> rows;
  PngMessages messages;
  if (!encodeInto(image, content, out, rows, messages)) throw RuntimeFailure("PNG encoding failed: " + messages.error);
  return out;
}

}  // namespace hullmap
