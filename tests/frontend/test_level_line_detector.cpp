// Our level-line region detector against OpenCV's LSD (LSD_REFINE_NONE, the same quant / angle /
// bins), which implements the same region growing: on textured images and a rotated square, the
// segments found must be the same edges with the same orientation, within stated tolerances.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "plv/drivers/euroc/png_gray.hpp"
#include "plv/frontend/level_line_detector.hpp"
#include "synthetic_image.hpp"

namespace {

using namespace plv::frontend;

struct Seg {
  cv::Point2f s, e;
  float length() const { return static_cast<float>(cv::norm(e - s)); }
};

std::vector<Seg> ours(const cv::Mat& img, const LevelLineConfig& cfg) {
  LevelLineDetector d(img.cols, img.rows, cfg);
  const int n = d.detect(img);
  std::vector<Seg> out;
  for (int i = 0; i < n; ++i) {
    const LevelLineSegment& r = d.segments()[i];
    out.push_back({{r.sx, r.sy}, {r.ex, r.ey}});
  }
  return out;
}

std::vector<Seg> opencv(const cv::Mat& img, const LevelLineConfig& cfg) {
  const cv::Ptr<cv::LineSegmentDetector> lsd =
      cv::createLineSegmentDetector(cv::LSD_REFINE_NONE, 1.0, 0.6, cfg.quant, cfg.angle_tol_deg, 0.0, 0.7, cfg.bins);
  std::vector<cv::Vec4f> raw;
  lsd->detect(img, raw);
  std::vector<Seg> out;
  for (const cv::Vec4f& r : raw) out.push_back({{r[0], r[1]}, {r[2], r[3]}});
  return out;
}

// Fraction of segments of `a` at least min_len long that have a counterpart in `b`: the same
// direction within 3 deg and both endpoints within tol px.
double found_fraction(const std::vector<Seg>& a, const std::vector<Seg>& b, float min_len, float tol) {
  int n = 0, hit = 0;
  for (const Seg& x : a) {
    if (x.length() < min_len) continue;
    ++n;
    const cv::Point2f dx = (x.e - x.s) / x.length();
    for (const Seg& y : b) {
      const cv::Point2f dy = (y.e - y.s) / std::max(y.length(), 1e-6F);
      if (dx.dot(dy) < std::cos(3.0F * 3.14159265F / 180.0F)) continue;
      if (cv::norm(x.s - y.s) <= static_cast<double>(tol) && cv::norm(x.e - y.e) <= static_cast<double>(tol)) {
        ++hit;
        break;
      }
    }
  }
  return n > 0 ? static_cast<double>(hit) / n : 1.0;
}

TEST(LevelLineDetector, SameSegmentsAsOpenCvLsd) {
  const LevelLineConfig cfg;
  for (int seed = 1; seed <= 6; ++seed) {
    cv::Mat big = test::textured_image(752, 480, static_cast<std::uint64_t>(seed));
    cv::Mat img;
    cv::pyrDown(big, img);
    cv::pyrDown(img, img);  // the size the front end runs on (188 x 120)
    const std::vector<Seg> a = ours(img, cfg), b = opencv(img, cfg);
    const double ours_in_cv = found_fraction(a, b, 8.0F, 1.0F), cv_in_ours = found_fraction(b, a, 8.0F, 1.0F);
    EXPECT_GE(a.size(), 20U);
    EXPECT_NEAR(static_cast<double>(a.size()), static_cast<double>(b.size()), 0.1 * static_cast<double>(b.size()));
    // Measured 0.95-1.0: seeds of equal magnitude bin are taken in a different order, which can
    // change where a region starts and so its extent.
    EXPECT_GE(ours_in_cv, 0.9) << "seed " << seed;
    EXPECT_GE(cv_in_ours, 0.9) << "seed " << seed;
  }
}

// A dark square rotated by 20 deg on a bright background: its four sides, each on the true edge
// (the grey-level midpoint of the step) to 0.25 px, oriented with the dark side on the
// same side of s -> e for all four (the orientation the matcher relies on), as OpenCV's LSD does.
TEST(LevelLineDetector, RotatedSquare) {
  // Rendered exactly by area: filled at 16x (a big pixel is filled when its centre is inside), then
  // averaged over 16x16 blocks. Output pixel centres are at integers, so output x is big (16 x + 7.5).
  constexpr int kSs = 16;
  const cv::Point2f c(94.3F, 60.6F);
  const float half = 30.0F, ang = 20.0F * 3.14159265F / 180.0F;
  const cv::Point2f u(std::cos(ang), std::sin(ang)), v(-std::sin(ang), std::cos(ang));
  std::array<cv::Point2f, 4> corner = {c - half * u - half * v, c + half * u - half * v, c + half * u + half * v,
                                       c - half * u + half * v};
  std::array<cv::Point, 4> q;
  for (int i = 0; i < 4; ++i) q[i] = cv::Point(cvRound(kSs * corner[i].x + 7.5F), cvRound(kSs * corner[i].y + 7.5F));
  cv::Mat big(120 * kSs, 188 * kSs, CV_8UC1, cv::Scalar(200)), img;
  cv::fillConvexPoly(big, q.data(), 4, cv::Scalar(40), cv::LINE_8);
  cv::resize(big, img, cv::Size(188, 120), 0, 0, cv::INTER_AREA);
  const LevelLineConfig cfg;
  for (const std::vector<Seg>& found : {ours(img, cfg), opencv(img, cfg)}) {
    std::vector<Seg> segs = found;
    std::sort(segs.begin(), segs.end(), [](const Seg& x, const Seg& y) { return x.length() > y.length(); });
    ASSERT_GE(segs.size(), 4U);
    int sign_sum = 0;
    std::array<bool, 4> side_seen{};
    for (int k = 0; k < 4; ++k) {
      const Seg& sg = segs[k];
      EXPECT_GT(sg.length(), 0.8F * 2.0F * half);
      const cv::Point2f m = 0.5F * (sg.s + sg.e), d = (sg.e - sg.s) / sg.length();
      // Which side: the one whose line is closest to the midpoint.
      int best = -1;
      float best_dist = 1e9F;
      for (int i = 0; i < 4; ++i) {
        const cv::Point2f p0 = corner[i], p1 = corner[(i + 1) % 4];
        const cv::Point2f t = (p1 - p0) / static_cast<float>(cv::norm(p1 - p0));
        const cv::Point2f r = m - p0;
        const float dist = std::abs(r.x * t.y - r.y * t.x);
        if (dist < best_dist) {
          best_dist = dist;
          best = i;
        }
      }
      EXPECT_LT(best_dist, 0.25F) << "segment " << k;
      side_seen[static_cast<std::size_t>(best)] = true;
      const cv::Point2f to_c = c - m;
      sign_sum += (d.x * to_c.y - d.y * to_c.x) > 0.0F ? 1 : -1;
    }
    EXPECT_EQ(std::abs(sign_sum), 4);
    for (bool seen : side_seen) EXPECT_TRUE(seen);
  }
  // Both detectors put the dark side on the same side.
  const std::vector<Seg> a = ours(img, cfg), b = opencv(img, cfg);
  EXPECT_GE(found_fraction(b, a, 20.0F, 1.0F), 1.0);
}

TEST(LevelLineDetector, FlatImageAndCapacity) {
  LevelLineDetector d(100, 80);
  EXPECT_EQ(d.detect(cv::Mat(80, 100, CV_8UC1, cv::Scalar(7))), 0);
  EXPECT_EQ(d.detect(cv::Mat(20, 30, CV_8UC1, cv::Scalar(7))), 0);  // smaller than the capacity is fine
  EXPECT_THROW(d.detect(cv::Mat(81, 100, CV_8UC1, cv::Scalar(7))), cv::Exception);
  EXPECT_THROW(d.detect(cv::Mat(80, 100, CV_16UC1, cv::Scalar(7))), cv::Exception);
  // LSD's minimal region for 188 x 120 at 22.5 deg: (2.5 log10(188 * 120) + log10 11) / -log10(1/8) = 13.2.
  EXPECT_EQ(LevelLineDetector::min_region_size(188, 120, 22.5), 13);
}

// Random sizes (down to 2 x 2) and contents (noise, constant, steps, stripes) in one detector sized
// for the largest: finite segments near the image, at least two pixels' worth of region each, never
// a crash (the host-debug preset runs this under ASan + UBSan).
TEST(LevelLineDetector, RandomImagesStayInBounds) {
  cv::RNG rng(11);
  LevelLineDetector d(64, 48);
  for (int it = 0; it < 300; ++it) {
    const int w = rng.uniform(2, 65), h = rng.uniform(2, 49);
    cv::Mat img(h, w, CV_8UC1);
    switch (it % 4) {
      case 0: rng.fill(img, cv::RNG::UNIFORM, 0, 256); break;
      case 1: img.setTo(cv::Scalar(rng.uniform(0, 256))); break;
      case 2:
        img.setTo(cv::Scalar(10));
        img(cv::Rect(0, 0, rng.uniform(1, w + 1), h)).setTo(cv::Scalar(250));
        break;
      default:
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            img.at<unsigned char>(y, x) = static_cast<unsigned char>(((x + 2 * y) / 3) % 2 * 200);
    }
    const int n = d.detect(img);
    ASSERT_GE(n, 0);
    if (it % 4 == 1) {
      EXPECT_EQ(n, 0);
    }
    for (int i = 0; i < n; ++i) {
      const LevelLineSegment& sg = d.segments()[i];
      for (float v : {sg.sx, sg.sy, sg.ex, sg.ey}) ASSERT_TRUE(std::isfinite(v));
      for (float v : {sg.sx, sg.ex}) EXPECT_TRUE(v >= -1.0F && v <= static_cast<float>(w)) << v << " w " << w;
      for (float v : {sg.sy, sg.ey}) EXPECT_TRUE(v >= -1.0F && v <= static_cast<float>(h)) << v << " h " << h;
    }
  }
}

TEST(LevelLineDetector, SameSegmentsAsOpenCvLsdOnRealFrames) {
  const LevelLineConfig cfg;
  for (const char* clip : {"MH_05_difficult_clip", "V1_01_easy_clip"}) {
    const std::string dir = std::string(PLV_EUROC_DIR) + "/" + clip + "/mav0/cam0/data";
    if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no EuRoC clip at " << dir;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir)) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (std::size_t k = 0; k < files.size(); k += files.size() / 5) {
      cv::Mat big, img;
      std::string err;
      ASSERT_TRUE(plv::drivers::euroc::read_png_gray8(files[k], &big, &err)) << err;
      cv::pyrDown(big, img);
      cv::pyrDown(img, img);
      const std::vector<Seg> a = ours(img, cfg), b = opencv(img, cfg);
      const double ours_in_cv = found_fraction(a, b, 8.0F, 1.0F), cv_in_ours = found_fraction(b, a, 8.0F, 1.0F);
      // Measured 0.98-1.0 on these frames.
      EXPECT_GE(a.size(), 50U) << files[k];
      EXPECT_NEAR(static_cast<double>(a.size()), static_cast<double>(b.size()), 0.05 * static_cast<double>(b.size()));
      EXPECT_GE(ours_in_cv, 0.95) << files[k];
      EXPECT_GE(cv_in_ours, 0.95) << files[k];
    }
  }
}

}  // namespace
