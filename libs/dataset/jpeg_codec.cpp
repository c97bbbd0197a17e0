// SPDX-License-Identifier: GPL-3.0-or-later
// JPEG through libjpeg (Debian's libjpeg-turbo, whose JCS_EXT_BGR gives
// OpenCV's channel order directly).
#include <cstdio>  // jpeglib.h needs FILE declared first
#include <jpeglib.h>

#include <csetjmp>
#include <cstdlib>

#include "core/error.h"
#include "dataset/image_codecs.h"

namespace hullmap {
namespace {

// libjpeg's error_exit must not return: it jumps back to the setjmp in
// decodeInto or encodeInto, whose frames hold nothing with a destructor to skip.
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void recordError(j_common_ptr decoder) {
  auto* errors = reinterpret_cast<JpegErrors*>(decoder->err);
  (*decoder->err->format_message)(decoder, errors->message);
  std::longjmp(errors->jump, 1);
}
void ignoreMessage(j_common_ptr) {}  // warnings (a corrupt marker skipped) leave the image readable

bool decodeInto(const unsigned char* bytes, size_t size, cv::Mat& image, JpegErrors& errors, bool& cmyk) {
  jpeg_decompress_struct decoder;
  decoder.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = recordError;
  errors.manager.output_message = ignoreMessage;
  if (setjmp(errors.jump)) {
    jpeg_destroy_decompress(&decoder);
    return false;
  }
  jpeg_create_decompress(&decoder);
  jpeg_mem_src(&decoder, bytes, static_cast<unsigned long>(size));
  jpeg_read_header(&decoder, TRUE);
  if (decoder.jpeg_color_space == JCS_CMYK || decoder.jpeg_color_space == JCS_YCCK) {
    cmyk = true;
    jpeg_destroy_decompress(&decoder);
    return false;
  }
  const bool grey = decoder.num_components == 1;
  decoder.out_color_space = grey ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(&decoder);
  image.create(static_cast<int>(decoder.output_height), static_cast<int>(decoder.output_width), grey ? CV_8UC1 : CV_8UC3);
  while (decoder.output_scanline < decoder.output_height) {
    JSAMPROW row = image.ptr(static_cast<int>(decoder.output_scanline));
    jpeg_read_scanlines(&decoder, &row, 1);
  }
  jpeg_finish_decompress(&decoder);
  jpeg_destroy_decompress(&decoder);
  return true;
}

// Compresses an 8-bit BGR image into `out` (libjpeg's own buffer, freed
// here); false with the library's message where it fails.
bool encodeInto(const cv::Mat& image, int quality, std::string& out, JpegErrors& errors) {
  jpeg_compress_struct encoder;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  encoder.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = recordError;
  errors.manager.output_message = ignoreMessage;
  if (setjmp(errors.jump)) {
    jpeg_destroy_compress(&encoder);
    std::free(buffer);
    return false;
  }
  jpeg_create_compress(&encoder);
  jpeg_mem_dest(&encoder, &buffer, &size);
  encoder.image_width = static_cast<JDIMENSION>(image.cols);
  encoder.image_height = static_cast<JDIMENSION>(image.rows);
  encoder.input_components = 3;
  encoder.in_color_space = JCS_EXT_BGR;
  jpeg_set_defaults(&encoder);
  jpeg_set_quality(&encoder, quality, TRUE);
  // Full-resolution chroma (4:4:4): a texture's colour edges (a red rust
  // streak, a green weed) would smear over two texels with the default 4:2:0.
  for (int c = 0; c < encoder.num_components; ++c) encoder.comp_info[c].h_samp_factor = encoder.comp_info[c].v_samp_factor = 1;
  jpeg_start_compress(&encoder, TRUE);
  while (encoder.next_scanline < encoder.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr(static_cast<int>(encoder.next_scanline)));
    jpeg_write_scanlines(&encoder, &row, 1);
  }
  jpeg_finish_compress(&encoder);
  jpeg_destroy_compress(&encoder);
  out.assign(reinterpret_cast<const char*>(buffer), size);
  std::free(buffer);
  return true;
}

}  // namespace

std::string encodeJpeg(const cv::Mat& image, int quality) {
  if (image.type() != CV_8UC3 || image.empty()) throw InputError("JPEG holds the project's 8-bit colour images");
  if (quality < 1 || quality > 100) throw InputError("JPEG quality must be 1 to 100");
  std::string out;
  JpegErrors errors{};
  if (!encodeInto(image, quality, out, errors)) throw RuntimeFailure(std::string("JPEG: ") + errors.message);
  return out;
}

cv::Mat decodeJpeg(const unsigned char* bytes, size_t size, std::string& problem) {
  cv::Mat image;
  JpegErrors errors{};
  bool cmyk = false;
  if (!decodeInto(bytes, size, image, errors, cmyk)) {
    problem = cmyk ? "is a CMYK JPEG; cameras write grey or colour (YCbCr)" : std::string("cannot be decoded: ") + errors.message;
    return {};
  }
  return image;
}

}  // namespace hullmap
