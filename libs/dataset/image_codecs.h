// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>
#include <string>

namespace hullmap {

// The image formats the project reads and writes, on the formats' own
// libraries (libpng, libjpeg-turbo, libtiff) rather than OpenCV's
// imgcodecs: that one library loads 140 others (GDAL, HDF5, DICOM, ...)
// into every start of the program, 0.1 s of a one-pair stereo run.
// Images are OpenCV's: colour in its channel order (blue, green, red,
// alpha), samples as the file holds them (8 or 16 bits, or float32).
//
// Each decoder returns the whole image, or an empty one with the reason in
// `problem` (the library's own words where it gives some).

// PNG: every colour type and bit depth the format has. Grey and colour
// stay 1 and 3 channels, with alpha 4 (grey with alpha as BGRA); palettes
// become BGR (BGRA with a transparent entry); 1, 2 and 4-bit grey 8-bit;
// 16 bits stay 16.
cv::Mat decodePng(const unsigned char* bytes, size_t size, std::string& problem);
// JPEG: 8-bit grey or BGR; CMYK JPEGs are refused.
cv::Mat decodeJpeg(const unsigned char* bytes, size_t size, std::string& problem);
// TIFF with one channel, the project's maps: 8 or 16-bit unsigned, or
// float32; in strips (not tiles), any compression libtiff decodes.
cv::Mat decodeTiff(const unsigned char* bytes, size_t size, std::string& problem);

// PNG of an 8 or 16-bit image with 1, 3 or 4 channels, made for speed
// (previews and heat maps are written per frame) in one of two ways,
// measured on a 1282 x 1110 colour picture of each kind (zlib's fastest
// level and libpng's filter chosen per row: 0.13 s and 2.4 MB for the
// photograph, 0.10 s and 1.5 MB for the chart):
enum class PngContent {
  kPhotograph,  // each sample predicted from its neighbours (Paeth), run lengths coded: 0.06 s, 2.1 MB
  kChart,       // flat colours: no prediction, zlib's fastest level: 0.04 s, 0.96 MB
};
// Throws InputError for another kind of image.
std::string encodePng(const cv::Mat& image, PngContent content = PngContent::kPhotograph);
// Baseline JPEG of an 8-bit BGR image at `quality` (1 to 100), chroma at
// full resolution (4:4:4). Throws InputError for another kind of image.
std::string encodeJpeg(const cv::Mat& image, int quality);
// Uncompressed TIFF of a one-channel 8-bit, 16-bit or float32 image.
// Throws InputError for another kind of image.
std::string encodeTiff(const cv::Mat& image);

}  // namespace hullmap
