#include "png_gray.hpp"

#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

namespace plv::frontend::test {
namespace {

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

bool fail(std::string* err, const std::string& why) {
  *err = why;
  return false;
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Inflates all of `in` into exactly `expected` bytes.
bool inflate_all(const std::vector<unsigned char>& in, std::size_t expected, std::vector<unsigned char>* out,
                 std::string* err) {
  out->assign(expected, 0);
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) return fail(err, "zlib: inflateInit failed");
  zs.next_in = const_cast<Bytef*>(in.data());  // zlib's API is not const-correct; it does not write
  zs.avail_in = static_cast<uInt>(in.size());
  zs.next_out = out->data();
  zs.avail_out = static_cast<uInt>(expected);
  const int rc = inflate(&zs, Z_FINISH);
  const std::size_t produced = expected - zs.avail_out;
  inflateEnd(&zs);
  if (rc == Z_STREAM_END && produced == expected) return true;
  if (rc == Z_BUF_ERROR && produced == expected) return fail(err, "image data: more data than the image size");
  if (rc == Z_BUF_ERROR || rc == Z_STREAM_END)
    return fail(err, "image data: " + std::to_string(produced) + " bytes, expected " + std::to_string(expected));
  return fail(err, std::string("image data: zlib error ") + (zs.msg ? zs.msg : std::to_string(rc)));
}

}  // namespace

bool decode_png_gray(const unsigned char* data, std::size_t size, cv::Mat* out, std::string* err) {
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 || std::memcmp(data, kSig, 8) != 0) return fail(err, "not a PNG file (bad signature)");
  std::size_t pos = 8;
  std::uint32_t width = 0, height = 0;
  bool have_header = false, have_end = false;
  std::vector<unsigned char> idat;
  while (pos < size && !have_end) {
    if (size - pos < 12) return fail(err, "truncated chunk header at byte " + std::to_string(pos));
    const std::uint32_t len = be32(data + pos);
    const unsigned char* type = data + pos + 4;
    const std::string name(reinterpret_cast<const char*>(type), 4);
    if (len > size - pos - 12) return fail(err, "chunk " + name + " truncated at byte " + std::to_string(pos));
    const unsigned char* body = data + pos + 8;
    const std::uint32_t crc = be32(body + len);
    if (crc32(crc32(0L, Z_NULL, 0), type, len + 4) != crc) return fail(err, "chunk " + name + ": CRC mismatch");
    if (name == "IHDR") {
      if (have_header || len != 13) return fail(err, "bad IHDR chunk");
      width = be32(body);
      height = be32(body + 4);
      if (width == 0 || height == 0 || width > 16384 || height > 16384)
        return fail(err, "unsupported size " + std::to_string(width) + "x" + std::to_string(height));
      if (body[8] != 8 || body[9] != 0)
        return fail(err, "unsupported format: bit depth " + std::to_string(body[8]) + ", colour type " +
                             std::to_string(body[9]) + " (only 8-bit greyscale)");
      if (body[10] != 0 || body[11] != 0) return fail(err, "bad compression or filter method");
      if (body[12] != 0) return fail(err, "unsupported: interlaced");
      have_header = true;
    } else if (!have_header) {
      return fail(err, "first chunk is " + name + ", not IHDR");
    } else if (name == "IDAT") {
      idat.insert(idat.end(), body, body + len);
    } else if (name == "IEND") {
      have_end = true;
    } else if ((type[0] & 0x20) == 0) {
      return fail(err, "unsupported critical chunk " + name);
    }  // ancillary chunks are skipped
    pos += 12 + static_cast<std::size_t>(len);
  }
  if (!have_header) return fail(err, "no IHDR chunk");
  if (!have_end) return fail(err, "no IEND chunk (truncated file)");
  if (idat.empty()) return fail(err, "no image data");
  const std::size_t stride = static_cast<std::size_t>(width) + 1;  // filter byte + one byte per pixel
  std::vector<unsigned char> raw;
  if (!inflate_all(idat, stride * height, &raw, err)) return false;
  cv::Mat img(static_cast<int>(height), static_cast<int>(width), CV_8UC1);
  for (std::uint32_t y = 0; y < height; ++y) {
    const unsigned char* f = raw.data() + y * stride;
    const unsigned char* src = f + 1;
    unsigned char* dst = img.ptr<unsigned char>(static_cast<int>(y));
    const unsigned char* up = y > 0 ? img.ptr<unsigned char>(static_cast<int>(y - 1)) : nullptr;
    for (std::uint32_t x = 0; x < width; ++x) {
      const int a = x > 0 ? dst[x - 1] : 0, b = up ? up[x] : 0, c = (up && x > 0) ? up[x - 1] : 0;
      int pred = 0;
      switch (f[0]) {
        case 0: pred = 0; break;
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) / 2; break;
        case 4: pred = paeth(a, b, c); break;
        default: return fail(err, "row " + std::to_string(y) + ": bad filter type " + std::to_string(f[0]));
      }
      dst[x] = static_cast<unsigned char>((src[x] + pred) & 0xff);
    }
  }
  *out = img;
  return true;
}

bool read_png_gray(const std::string& path, cv::Mat* out, std::string* err) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return fail(err, path + ": cannot open");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (!decode_png_gray(bytes.data(), bytes.size(), out, err)) {
    *err = path + ": " + *err;
    return false;
  }
  return true;
}

}  // namespace plv::frontend::test
