// The tests' PNG reader: images written here with every row filter (our own small encoder: zlib
// and CRCs) decode exactly; odd sizes; each unsupported format and corruption gives its named
// error; fuzz: every truncation and random byte edits give an error or an image of the declared
// size, never a crash (run under ASan+UBSan in the host-debug preset). The host's EuRoC test also
// checks it against cv::imread on real frames.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "png_gray.hpp"

namespace {

using plv::frontend::test::decode_png_gray;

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
  EXPECT_NE(error_of(bad).find("IHDR: CRC mismatch"), std::string::npos);
  EXPECT_NE(error_of(encode(img, {5})).find("bad filter type 5"), std::string::npos);
  auto no_end = good;
  no_end.resize(good.size() - 12);
  EXPECT_NE(error_of(no_end).find("no IEND"), std::string::npos);
  EXPECT_NE(error_of(std::vector<unsigned char>(good.begin(), good.begin() + 20)).find("truncated"), std::string::npos);
  std::string err;
  cv::Mat out;
  EXPECT_FALSE(plv::frontend::test::read_png_gray("/nonexistent/x.png", &out, &err));
  EXPECT_NE(err.find("/nonexistent/x.png: cannot open"), std::string::npos);
}

TEST(PngGray, FuzzTruncationsAndEdits) {
  const cv::Mat img = random_image(24, 12, 5);
  const auto good = encode(img, {0, 1, 2, 3, 4});
  cv::Mat out;
  std::string err;
  for (std::size_t n = 0; n < good.size(); ++n) {
    std::vector<unsigned char> t(good.begin(), good.begin() + static_cast<long>(n));
    EXPECT_FALSE(decode_png_gray(t.data(), t.size(), &out, &err)) << "truncated to " << n;
  }
  std::mt19937 rng(11);
  int decoded = 0;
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
    cv::Mat o;
    if (decode_png_gray(v.data(), v.size(), &o, &err)) {
      ++decoded;
      EXPECT_EQ(o.type(), CV_8UC1);
      EXPECT_GT(o.rows, 0);
    }
  }
  EXPECT_LT(decoded, 300) << "CRCs make almost every edit an error";
}

}  // namespace
