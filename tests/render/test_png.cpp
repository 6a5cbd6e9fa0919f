// The stored-deflate PNG encoder: CRC, chunk layout, and a decode of its zlib stream back to the pixels.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "plv/render/png.hpp"

namespace plv::render {
namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24U) | (std::uint32_t{p[1]} << 16U) | (std::uint32_t{p[2]} << 8U) | p[3];
}

TEST(RenderPng, Crc32CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926U);
}

TEST(RenderPng, ChunksCrcsAndPixelsRoundTrip) {
  for (const auto& wh : {std::pair<int, int>{752, 480}, {3, 2}, {1, 1}}) {
    const int W = wh.first, H = wh.second;
    std::vector<std::uint8_t> px(static_cast<std::size_t>(W) * H);
    for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>(i * 7 + i / 13);
    std::vector<std::uint8_t> png;
    encode_png_gray8(px.data(), W, H, &png);
    ASSERT_GT(png.size(), 8U);
    EXPECT_EQ(std::memcmp(png.data(), "\x89PNG\r\n\x1a\n", 8), 0);
    std::size_t pos = 8;
    std::vector<std::uint8_t> idat;
    std::vector<std::string> types;
    while (pos + 12 <= png.size()) {
      const std::uint32_t len = be32(&png[pos]);
      ASSERT_LE(pos + 12 + len, png.size());
      types.emplace_back(reinterpret_cast<const char*>(&png[pos + 4]), 4);
      EXPECT_EQ(be32(&png[pos + 8 + len]), crc32(&png[pos + 4], len + 4)) << types.back();
      if (types.back() == "IHDR") {
        EXPECT_EQ(be32(&png[pos + 8]), static_cast<std::uint32_t>(W));
        EXPECT_EQ(be32(&png[pos + 12]), static_cast<std::uint32_t>(H));
        EXPECT_EQ(png[pos + 16], 8);  // bit depth
        EXPECT_EQ(png[pos + 17], 0);  // greyscale
      }
      if (types.back() == "IDAT") idat.insert(idat.end(), &png[pos + 8], &png[pos + 8 + len]);
      pos += 12 + len;
    }
    EXPECT_EQ(pos, png.size());
    ASSERT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
    // zlib header, stored blocks, Adler-32.
    ASSERT_GE(idat.size(), 6U);
    EXPECT_EQ((idat[0] * 256 + idat[1]) % 31, 0);
    std::vector<std::uint8_t> raw;
    std::size_t q = 2;
    for (;;) {
      const std::uint8_t hdr = idat[q];
      const std::uint16_t len = static_cast<std::uint16_t>(idat[q + 1] | (idat[q + 2] << 8));
      const std::uint16_t nlen = static_cast<std::uint16_t>(idat[q + 3] | (idat[q + 4] << 8));
      ASSERT_EQ(static_cast<std::uint16_t>(~len), nlen);
      ASSERT_EQ(hdr & 6, 0);  // stored
      raw.insert(raw.end(), &idat[q + 5], &idat[q + 5 + len]);
      q += 5 + len;
      if ((hdr & 1) != 0) break;
    }
    std::uint32_t a = 1, b = 0;
    for (const std::uint8_t c : raw) {
      a = (a + c) % 65521;
      b = (b + a) % 65521;
    }
    EXPECT_EQ(be32(&idat[q]), (b << 16U) | a);
    ASSERT_EQ(raw.size(), static_cast<std::size_t>(W + 1) * H);
    for (int v = 0; v < H; ++v) {
      EXPECT_EQ(raw[static_cast<std::size_t>(v) * (W + 1)], 0);  // filter: none
      EXPECT_EQ(std::memcmp(&raw[static_cast<std::size_t>(v) * (W + 1) + 1], &px[static_cast<std::size_t>(v) * W], W),
                0);
    }
  }
}

TEST(RenderPng, UnwritablePathIsANamedError) {
  std::vector<std::uint8_t> px(4, 0), scratch;
  std::string err;
  EXPECT_FALSE(write_png_gray8("/nonexistent-dir/x.png", px.data(), 2, 2, &scratch, &err));
  EXPECT_NE(err.find("/nonexistent-dir/x.png"), std::string::npos) << err;
}

}  // namespace
}  // namespace plv::render
