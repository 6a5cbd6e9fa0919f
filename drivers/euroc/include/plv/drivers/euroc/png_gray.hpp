#pragma once
// The one PNG decoder of the EuRoC replay (and of the tests that read EuRoC frames): 8-bit
// greyscale, non-interlaced PNGs (what EuRoC's cam0/data/*.png and plv_render's frames are), decoded
// with libpng on every target (the arm64 OpenCV subset has no imgcodecs). The pixels are the file's
// own (no gamma, no conversion), so they equal cv::imread's for these files. Anything else — not a
// PNG, truncated, corrupt (chunk CRC, zlib data, filter type), another bit depth or colour type,
// interlaced, larger than 16384 x 16384 — is an error naming the reason, never a partial image
// reported as good.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace plv::drivers::euroc {

/// An image's size as its IHDR chunk declares it (0 x 0: no header read).
struct PngSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::size_t bytes() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
};

/// Decodes `size` bytes of PNG into dst (row-major, stride = width). *header gets the declared size
/// as soon as the header is read, also when decoding then fails. Returns false with *error set to the
/// reason: a bad file, or an image of more than `capacity` bytes (then nothing is decoded, so
/// capacity 0 reads just the header). On a failure after the header, dst may be partly written.
/// Allocates only libpng's own state (its structs, the zlib stream, a row buffer).
bool decode_png_gray8(const std::uint8_t* data, std::size_t size, std::uint8_t* dst, std::size_t capacity,
                      PngSize* header, std::string* error);

/// Reads the file at path into *bytes (resized to the file's size; its capacity is kept, so a
/// reused vector stops allocating once it holds the largest file). False with *error on failure.
bool read_file_bytes(const std::string& path, std::vector<std::uint8_t>* bytes, std::string* error);

/// Reads and decodes the file at path into *out (CV_8UC1, allocated here); errors are prefixed with
/// the path, and *out is left untouched on failure. For tests and tools; the replay source decodes
/// into its own buffers with the two functions above.
bool read_png_gray8(const std::string& path, cv::Mat* out, std::string* error);

}  // namespace plv::drivers::euroc
