// SPDX-License-Identifier: GPL-3.0-or-later
// JPEG through libjpeg (Debian's libjpeg-turbo, whose JCS_EXT_BGR gives
// OpenCV's channel order directly).
#include <cstdio>  // jpeglib.h needs FILE declared first
#include <jpeglib.h>

#include <csetjmp>

#include "dataset/image_codecs.h"

namespace hullmap {
namespace {

// libjpeg's error_exit must not return: it jumps back to the setjmp in
// decodeInto, whose frame holds nothing with a destructor to skip.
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

}  // namespace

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
