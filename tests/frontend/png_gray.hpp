#pragma once
// A small PNG reader for the tests: 8-bit greyscale, non-interlaced images (what EuRoC's cam0 frames
// are), decoded with zlib. It exists because the aarch64 target has no opencv_imgcodecs; the host
// tests check it against cv::imread on the real frames. Anything else gives an error naming the file
// and the reason (bad signature, chunk CRC, truncation, unsupported format, corrupt data), never a
// partial image.
#include <cstddef>
#include <opencv2/core.hpp>
#include <string>

namespace plv::frontend::test {

/// Decodes `size` bytes of PNG into *out (CV_8UC1). On failure returns false, leaves *out untouched
/// and sets *err to the reason. Images are limited to 16384 x 16384.
bool decode_png_gray(const unsigned char* data, std::size_t size, cv::Mat* out, std::string* err);

/// Reads and decodes a file; errors are prefixed with the path.
bool read_png_gray(const std::string& path, cv::Mat* out, std::string* err);

}  // namespace plv::frontend::test
