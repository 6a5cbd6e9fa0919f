// The EuRoC driver's PNG decoder (plv/drivers/euroc/png_gray.hpp, libpng): images written here with
// every row filter (the test's own small encoder: zlib and CRCs) and plv_render's frames decode
// exactly; odd sizes; each unsupported format and corruption gives its named error and a too-small
// buffer is refused before decoding; fuzz: every truncation and random byte edits (of a deflated and
// of a stored-block file) give an error or an image of the declared size, never a crash (run under
// ASan+UBSan in the host-debug preset). tests/frontend's EuRoC test checks it against cv::imread on
// real frames.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/temp_dir.hpp"
#include "plv/drivers/euroc/png_gray.hpp"
#include "plv/render/png.hpp"

namespace {

using plv::drivers::euroc::PngSize;

// decode_png_gray8 into a cv::Mat of the declared size (allocated after reading the header).
bool decode_png_gray(const std::uint8_t* data, std::size_t size, cv::Mat* out, std::string* err) {
  PngSize header;
  if (!plv::drivers::euroc::decode_png_gray8(data, size, nullptr, 0, &header, err) && header.bytes() == 0) return false;
  cv::Mat img(static_cast<int>(header.height), static_cast<int>(header.width), CV_8UC1);
  if (!plv::drivers::euroc::decode_png_gray8(data, size, img.data, header.bytes(), &header, err)) return false;
  *out = img;
  return true;
}

void put32(std::vector<unsigned char>* v, std::uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v->push_back(static_cast<unsigned char>((x >> s) & 0xff));
}

void chunk(std::vector<unsigned char>* png, const char* type, const std::vector<unsigned char>& body) {
  put32(png, static_cast<std::uint32_t>(body.size()));
  std::vector<unsigned char> tb(type, type + 4);
  tb.insert(tb.end(), body.begin(), body.end());
  png->insert(png->end(), tb.begin(), tb.end());
  put32(png, static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), tb.data(), static_cast<uInt>(tb.size()))));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
}

// Encodes with row y using filter filters[y % size]; header fields can be overridden.
std::vector<unsigned char> encode(const cv::Mat& img, const std::vector<int>& filters, int bit_depth = 8,
                                  int colour = 0, int interlace = 0) {
  std::vector<unsigned char> raw;
  for (int y = 0; y < img.rows; ++y) {
    const int f = filters[static_cast<std::size_t>(y) % filters.size()];
    raw.push_back(static_cast<unsigned char>(f));
    for (int x = 0; x < img.cols; ++x) {
      const int v = img.at<unsigned char>(y, x);
      const int a = x > 0 ? img.at<unsigned char>(y, x - 1) : 0;
      const int b = y > 0 ? img.at<unsigned char>(y - 1, x) : 0;
      const int c = (x > 0 && y > 0) ? img.at<unsigned char>(y - 1, x - 1) : 0;
      const int pred = f == 0 ? 0 : f == 1 ? a : f == 2 ? b : f == 3 ? (a + b) / 2 : paeth(a, b, c);
      raw.push_back(static_cast<unsigned char>((v - pred) & 0xff));
    }
  }
  uLongf zlen = compressBound(static_cast<uLong>(raw.size()));
  std::vector<unsigned char> z(zlen);
  EXPECT_EQ(compress2(z.data(), &zlen, raw.data(), static_cast<uLong>(raw.size()), 6), Z_OK);
  z.resize(zlen);
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<unsigned char> ihdr;
  put32(&ihdr, static_cast<std::uint32_t>(img.cols));
  put32(&ihdr, static_cast<std::uint32_t>(img.rows));
  ihdr.insert(ihdr.end(), {static_cast<unsigned char>(bit_depth), static_cast<unsigned char>(colour), 0, 0,
                           static_cast<unsigned char>(interlace)});
  chunk(&png, "IHDR", ihdr);
  chunk(&png, "tEXt", {'a', 0, 'b'});  // ancillary: skipped
  // Image data split over two IDAT chunks.
  const std::size_t half = z.size() / 2;
  chunk(&png, "IDAT", std::vector<unsigned char>(z.begin(), z.begin() + static_cast<long>(half)));
  chunk(&png, "IDAT", std::vector<unsigned char>(z.begin() + static_cast<long>(half), z.end()));
  chunk(&png, "IEND", {});
  return png;
}

cv::Mat random_image(int w, int h, unsigned seed) {
  cv::Mat m(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

TEST(PngGray, DecodesEveryFilterExactly) {
  for (int f = 0; f <= 4; ++f) {
    const cv::Mat img = random_image(37, 23, 10 + f);
    const auto png = encode(img, {f});
    cv::Mat out;
    std::string err;
    ASSERT_TRUE(decode_png_gray(png.data(), png.size(), &out, &err)) << "filter " << f << ": " << err;
    EXPECT_TRUE(same(out, img)) << "filter " << f;
  }
  const cv::Mat img = random_image(64, 40, 3);
  const auto png = encode(img, {0, 1, 2, 3, 4, 4, 2});
  cv::Mat out;
  std::string err;
  ASSERT_TRUE(decode_png_gray(png.data(), png.size(), &out, &err)) << err;
  EXPECT_TRUE(same(out, img));
  for (const cv::Size s : {cv::Size(1, 1), cv::Size(1, 9), cv::Size(9, 1)}) {
    const cv::Mat m = random_image(s.width, s.height, 7);
    const auto p = encode(m, {4, 3});
    ASSERT_TRUE(decode_png_gray(p.data(), p.size(), &out, &err)) << err;
    EXPECT_TRUE(same(out, m));
  }
}

std::string error_of(const std::vector<unsigned char>& png) {
  cv::Mat out(2, 2, CV_8UC1, cv::Scalar(7));
  std::string err;
  if (decode_png_gray(png.data(), png.size(), &out, &err)) return "decoded";
  EXPECT_EQ(out.rows, 2) << "output touched on failure";
  return err;
}

TEST(PngGray, NamedErrors) {
  const cv::Mat img = random_image(16, 8, 1);
  const auto good = encode(img, {1});
  EXPECT_NE(error_of(encode(img, {0}, 16)).find("bit depth 16"), std::string::npos);
  EXPECT_NE(error_of(encode(img, {0}, 8, 2)).find("colour type 2"), std::string::npos);
  EXPECT_NE(error_of(encode(img, {0}, 8, 0, 1)).find("interlaced"), std::string::npos);
  EXPECT_NE(error_of({1, 2, 3}).find("bad signature"), std::string::npos);
  auto bad = good;
  bad[8 + 8 + 2] ^= 0x10;  // inside IHDR's body: CRC
  EXPECT_NE(error_of(bad).find("IHDR: CRC error"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of(encode(img, {5})).find("bad adaptive filter value"), std::string::npos)
      << error_of(encode(img, {5}));
  auto no_end = good;
  no_end.resize(good.size() - 12);
  EXPECT_EQ(error_of(no_end), "truncated: the file ends after " + std::to_string(no_end.size()) + " bytes");
  EXPECT_NE(error_of(std::vector<unsigned char>(good.begin(), good.begin() + 20)).find("truncated"), std::string::npos);
  // A corrupt length of an ancillary chunk (the tEXt after IHDR): 2 GB declared, skipped unread
  // (libpng would otherwise allocate and clear it before finding the file short).
  std::vector<unsigned char> huge(good.begin(), good.begin() + 8 + 25);  // signature, IHDR
  put32(&huge, 0x7fffffffU);
  huge.insert(huge.end(), {'t', 'E', 'X', 't', 'a', 0, 'b'});
  EXPECT_EQ(error_of(huge), "truncated: the file ends after " + std::to_string(huge.size()) + " bytes");
  std::string err;
  cv::Mat out;
  EXPECT_FALSE(plv::drivers::euroc::read_png_gray8("/nonexistent/x.png", &out, &err));
  EXPECT_EQ(err, "/nonexistent/x.png: cannot open: No such file or directory");
}

TEST(PngGray, RenderFramesDecodeExactly) {
  const cv::Mat img = random_image(61, 17, 4);
  std::vector<std::uint8_t> png;
  plv::render::encode_png_gray8(img.ptr<std::uint8_t>(0), img.cols, img.rows, &png);
  cv::Mat out;
  std::string err;
  ASSERT_TRUE(decode_png_gray(png.data(), png.size(), &out, &err)) << err;
  EXPECT_TRUE(same(out, img));
  const plv::test::TempDir tmp;
  std::string error;
  ASSERT_TRUE(
      plv::render::write_png_gray8(tmp.file("f.png"), img.ptr<std::uint8_t>(0), img.cols, img.rows, &png, &error))
      << error;
  cv::Mat from_file;
  ASSERT_TRUE(plv::drivers::euroc::read_png_gray8(tmp.file("f.png"), &from_file, &err)) << err;
  EXPECT_TRUE(same(from_file, img));
}

TEST(PngGray, SmallBufferRefusedBeforeDecoding) {
  const cv::Mat img = random_image(16, 8, 2);
  const auto png = encode(img, {2});
  std::vector<std::uint8_t> buf(16 * 8 - 1, 0xab);
  PngSize header;
  std::string err;
  EXPECT_FALSE(plv::drivers::euroc::decode_png_gray8(png.data(), png.size(), buf.data(), buf.size(), &header, &err));
  EXPECT_EQ(header.width, 16u);
  EXPECT_EQ(header.height, 8u);
  EXPECT_EQ(err, "the 16x8 image needs 128 bytes, the buffer holds 127");
  for (const std::uint8_t b : buf) ASSERT_EQ(b, 0xab) << "nothing decoded";
}

// Every truncation of `good` fails; random edits (replace, delete, insert 1-4 bytes) decode to an
// image that fits the buffer or fail, never writing past the buffer (guard bytes) or crashing.
void fuzz(const std::vector<std::uint8_t>& good, std::size_t capacity, unsigned seed, int* decoded) {
  constexpr std::size_t kGuard = 64;
  std::vector<std::uint8_t> buf(capacity + kGuard, 0x5a);
  PngSize header;
  std::string err;
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_FALSE(plv::drivers::euroc::decode_png_gray8(good.data(), n, buf.data(), capacity, &header, &err))
        << "truncated to " << n;
  }
  std::mt19937 rng(seed);
  for (int it = 0; it < 3000; ++it) {
    auto v = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % v.size();
      switch (rng() % 3) {
        case 0: v[at] = static_cast<unsigned char>(rng()); break;
        case 1: v.erase(v.begin() + static_cast<long>(at)); break;
        default: v.insert(v.begin() + static_cast<long>(at), static_cast<unsigned char>(rng())); break;
      }
      if (v.empty()) v.push_back(0);
    }
    if (plv::drivers::euroc::decode_png_gray8(v.data(), v.size(), buf.data(), capacity, &header, &err)) {
      ++*decoded;
      EXPECT_GT(header.width, 0u);
      EXPECT_GT(header.height, 0u);
      EXPECT_LE(header.bytes(), capacity);
    } else {
      EXPECT_FALSE(err.empty());
    }
    for (std::size_t g = capacity; g < buf.size(); ++g) ASSERT_EQ(buf[g], 0x5a) << "write past the buffer";
  }
}

TEST(PngGray, FuzzTruncationsAndEdits) {
  const cv::Mat img = random_image(24, 12, 5);
  int decoded = 0;
  fuzz(encode(img, {0, 1, 2, 3, 4}), 24 * 12, 11, &decoded);  // deflated (zlib), every filter
  EXPECT_LT(decoded, 300) << "CRCs make almost every edit an error";
  std::vector<std::uint8_t> stored;
  plv::render::encode_png_gray8(img.ptr<std::uint8_t>(0), img.cols, img.rows, &stored);
  decoded = 0;
  fuzz(stored, 24 * 12, 12, &decoded);  // plv_render's stored blocks
  EXPECT_LT(decoded, 300) << "CRCs make almost every edit an error";
}

}  // namespace
