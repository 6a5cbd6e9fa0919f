#include "plv/render/png.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace plv::render {
namespace {

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
    t[n] = c;
  }
  return t;
}

void put32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  out->push_back(static_cast<std::uint8_t>(v >> 24U));
  out->push_back(static_cast<std::uint8_t>(v >> 16U));
  out->push_back(static_cast<std::uint8_t>(v >> 8U));
  out->push_back(static_cast<std::uint8_t>(v));
}

// Append a chunk whose data is already at out[start + 8 ..] (length and type are written here).
void finish_chunk(std::vector<std::uint8_t>* out, std::size_t start) {
  const std::size_t len = out->size() - start - 8;
  const auto l = static_cast<std::uint32_t>(len);
  (*out)[start] = static_cast<std::uint8_t>(l >> 24U);
  (*out)[start + 1] = static_cast<std::uint8_t>(l >> 16U);
  (*out)[start + 2] = static_cast<std::uint8_t>(l >> 8U);
  (*out)[start + 3] = static_cast<std::uint8_t>(l);
  put32(out, crc32(out->data() + start + 4, len + 4));
}

void begin_chunk(std::vector<std::uint8_t>* out, const char* type) {
  for (int i = 0; i < 4; ++i) out->push_back(0);
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<std::uint8_t>(type[i]));
}

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  std::uint32_t c = crc ^ 0xFFFFFFFFU;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFFU] ^ (c >> 8U);
  return c ^ 0xFFFFFFFFU;
}

void encode_png_gray8(const std::uint8_t* pixels, int width, int height, std::vector<std::uint8_t>* png) {
  std::vector<std::uint8_t>& out = *png;
  out.clear();
  const std::size_t W = static_cast<std::size_t>(width), H = static_cast<std::size_t>(height);
  const std::size_t raw = (W + 1) * H;  // a filter byte per row
  const std::size_t blocks = raw / 65535 + 1;
  out.reserve(8 + 25 + 12 + 2 + raw + 5 * blocks + 4 + 12);
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  out.insert(out.end(), kSignature, kSignature + 8);

  std::size_t start = out.size();
  begin_chunk(&out, "IHDR");
  put32(&out, static_cast<std::uint32_t>(width));
  put32(&out, static_cast<std::uint32_t>(height));
  const std::uint8_t ihdr_tail[5] = {8, 0, 0, 0, 0};  // bit depth 8, greyscale, deflate, filter 0, no interlace
  out.insert(out.end(), ihdr_tail, ihdr_tail + 5);
  finish_chunk(&out, start);

  start = out.size();
  begin_chunk(&out, "IDAT");
  out.push_back(0x78);  // zlib: deflate, 32 KiB window
  out.push_back(0x01);  // no preset dictionary, fastest; (0x78 << 8 | 0x01) % 31 == 0
  // The raw stream (a filter byte 0 before each row) goes out in stored blocks of at most 65535 bytes;
  // row pieces are copied whole.
  std::uint32_t a = 1, b = 0;  // Adler-32 of the raw stream, reduced every 5552 bytes (zlib's NMAX)
  std::uint32_t since_mod = 0;
  std::size_t remaining = raw, row = 0, col = 0;  // col 0 is the filter byte
  while (remaining > 0) {
    const std::size_t n = remaining < 65535 ? remaining : 65535;
    remaining -= n;
    out.push_back(remaining == 0 ? 1 : 0);  // BFINAL, BTYPE = 00 (stored)
    const auto len = static_cast<std::uint16_t>(n);
    const auto nlen = static_cast<std::uint16_t>(~len);
    out.push_back(static_cast<std::uint8_t>(len & 0xFFU));
    out.push_back(static_cast<std::uint8_t>(len >> 8U));
    out.push_back(static_cast<std::uint8_t>(nlen & 0xFFU));
    out.push_back(static_cast<std::uint8_t>(nlen >> 8U));
    std::size_t k = 0;
    while (k < n) {
      std::size_t take = 1;
      const std::uint8_t* src = nullptr;
      if (col == 0) {
        out.push_back(0);
      } else {
        take = std::min(n - k, W + 1 - col);
        src = pixels + row * W + (col - 1);
        out.insert(out.end(), src, src + take);
      }
      for (std::size_t i = 0; i < take; ++i) {
        a += src != nullptr ? src[i] : 0U;
        b += a;
        if (++since_mod == 5552) {
          a %= 65521U;
          b %= 65521U;
          since_mod = 0;
        }
      }
      k += take;
      col += take;
      if (col == W + 1) {
        col = 0;
        ++row;
      }
    }
  }
  a %= 65521U;
  b %= 65521U;
  put32(&out, (b << 16U) | a);
  finish_chunk(&out, start);

  start = out.size();
  begin_chunk(&out, "IEND");
  finish_chunk(&out, start);
}

bool write_png_gray8(const std::string& path, const std::uint8_t* pixels, int width, int height,
                     std::vector<std::uint8_t>* scratch, std::string* error) {
  encode_png_gray8(pixels, width, height, scratch);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    if (error != nullptr) *error = "cannot create " + path + ": " + std::strerror(errno);
    return false;
  }
  const std::size_t n = std::fwrite(scratch->data(), 1, scratch->size(), f);
  const bool closed = std::fclose(f) == 0;
  if (n != scratch->size() || !closed) {
    if (error != nullptr) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace plv::render
