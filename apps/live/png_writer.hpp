#pragma once
// Minimal lossless PNG writer for 8-bit grey images (no zlib, no OpenCV): IHDR / IDAT / IEND with
// the image data in uncompressed ("stored") deflate blocks, CRC-32 per chunk and the zlib Adler-32.
// Files are ~1 byte per pixel; any PNG reader decodes them (the test checks with OpenCV).
#include <cstdint>
#include <string>

namespace plv::live {

bool write_grey_png(const std::string& path, const std::uint8_t* grey, std::uint32_t width, std::uint32_t height,
                    std::string* error);

}  // namespace plv::live
