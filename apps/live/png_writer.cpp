#include "png_writer.hpp"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace plv::live {

namespace {

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> t = [] {
    std::array<std::uint32_t, 256> r{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0U ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
      r[n] = c;
    }
    return r;
  }();
  return t;
}

std::uint32_t crc32(const std::uint8_t* p, std::size_t n, std::uint32_t crc = 0xFFFFFFFFU) {
  const auto& t = crc_table();
  for (std::size_t i = 0; i < n; ++i) crc = t[(crc ^ p[i]) & 0xFFU] ^ (crc >> 8U);
  return crc;
}

void put_be32(std::vector<std::uint8_t>* v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v->push_back(static_cast<std::uint8_t>((x >> s) & 0xFFU));
}

void chunk(std::vector<std::uint8_t>* out, const char type[5], const std::vector<std::uint8_t>& data) {
  put_be32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data.begin(), data.end());
  put_be32(out, crc32(out->data() + start, out->size() - start) ^ 0xFFFFFFFFU);
}

}  // namespace

bool write_grey_png(const std::string& path, const std::uint8_t* grey, std::uint32_t width, std::uint32_t height,
                    std::string* error) {
  if (width == 0 || height == 0 || width > 65535 || height > 65535) {
    *error = path + ": PNG size must be 1..65535 in each dimension";
    return false;
  }
  // Raw scanlines: filter byte 0 (none) + pixels.
  const std::size_t row = static_cast<std::size_t>(width) + 1;
  const std::size_t raw_size = row * height;
  std::vector<std::uint8_t> idat;
  idat.reserve(raw_size + raw_size / 65535 * 5 + 16);
  idat.push_back(0x78);  // zlib: deflate, 32 KiB window
  idat.push_back(0x01);  // no preset dictionary, fastest; (0x7801 % 31 == 0)
  std::uint32_t a = 1;
  std::uint32_t b = 0;
  auto adler = [&a, &b](const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const std::size_t k = n < 5552 ? n : 5552;  // largest run before the sums can overflow 32 bits
      for (std::size_t i = 0; i < k; ++i) {
        a += p[i];
        b += a;
      }
      a %= 65521U;
      b %= 65521U;
      p += k;
      n -= k;
    }
  };
  // Stored blocks of at most 65535 bytes, filled row by row (filter byte + pixels).
  std::vector<std::uint8_t> raw(raw_size);
  for (std::uint32_t y = 0; y < height; ++y) {
    raw[y * row] = 0;
    std::memcpy(&raw[y * row + 1], grey + static_cast<std::size_t>(y) * width, width);
  }
  adler(raw.data(), raw.size());
  for (std::size_t off = 0; off < raw_size; off += 65535) {
    const std::size_t n = raw_size - off < 65535 ? raw_size - off : 65535;
    const auto len = static_cast<std::uint16_t>(n);
    idat.push_back(off + n == raw_size ? 1 : 0);  // BFINAL, BTYPE = 00 (stored)
    idat.push_back(static_cast<std::uint8_t>(len & 0xFFU));
    idat.push_back(static_cast<std::uint8_t>(len >> 8U));
    idat.push_back(static_cast<std::uint8_t>(~len & 0xFFU));
    idat.push_back(static_cast<std::uint8_t>((~len >> 8U) & 0xFFU));
    idat.insert(idat.end(), raw.begin() + static_cast<std::ptrdiff_t>(off),
                raw.begin() + static_cast<std::ptrdiff_t>(off + n));
  }
  put_be32(&idat, (b << 16U) | a);

  std::vector<std::uint8_t> ihdr;
  put_be32(&ihdr, width);
  put_be32(&ihdr, height);
  ihdr.push_back(8);  // bit depth
  ihdr.push_back(0);  // colour type: grey
  ihdr.push_back(0);  // compression
  ihdr.push_back(0);  // filter
  ihdr.push_back(0);  // interlace
  std::vector<std::uint8_t> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  chunk(&file, "IHDR", ihdr);
  chunk(&file, "IDAT", idat);
  chunk(&file, "IEND", {});

  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    *error = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  const bool ok = std::fwrite(file.data(), 1, file.size(), f) == file.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    *error = path + ": write failed: " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace plv::live
