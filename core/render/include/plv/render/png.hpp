#pragma once
// A minimal PNG encoder for 8-bit greyscale images: one IDAT chunk holding a zlib stream of stored
// (uncompressed) deflate blocks, filter type 0 on every row. The bytes depend on the pixels only
// (no compressor, no library version), so rendered sequences are bit-identical everywhere. Files are
// about width * height bytes, like EuRoC's own PNGs.
#include <cstdint>
#include <string>
#include <vector>

namespace plv::render {

/// Encode a row-major mono8 image into *png (replacing its contents).
void encode_png_gray8(const std::uint8_t* pixels, int width, int height, std::vector<std::uint8_t>* png);

/// Encode and write to `path`; false with *error naming the file on failure.
bool write_png_gray8(const std::string& path, const std::uint8_t* pixels, int width, int height,
                     std::vector<std::uint8_t>* scratch, std::string* error);

/// CRC-32 (ISO-HDLC, as PNG uses) of n bytes, continuing from crc (0 to start).
std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0);

}  // namespace plv::render
