// The front end's own code allocates nothing per frame: with plv::alloc_counter linked, global
// operator new / delete and (outside sanitizer builds) malloc & co. are counting versions, and the descriptor,
// the line matcher, the VP estimator and the line detector run on warm objects with the counters on.
// (OpenCV's calls in the point tracker, and OpenCV's LSD when chosen instead of ours, do allocate; plv_frontend_bench
// counts those and docs/frontend.md lists them.)
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "plv/frontend/level_line_detector.hpp"
#include "plv/frontend/line_descriptor.hpp"
#include "plv/frontend/line_detector.hpp"
#include "plv/frontend/line_matcher.hpp"
#include "plv/frontend/line_tracker.hpp"
#include "plv/frontend/vanishing_points.hpp"
#include "plv/platform/alloc_counter.hpp"
#include "synthetic_image.hpp"

namespace {

using namespace plv::frontend;
using plv::CameraModel;
namespace alloc_counter = plv::platform::alloc_counter;

TEST(NoAlloc, CountersWork) { EXPECT_GE(alloc_counter::probe(), 2); }

TEST(NoAlloc, DescriptorMatcherTrackerMergeAndVpsAllocateNothing) {
  const cv::Mat img = test::textured_image(640, 480, 21);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(40, 600), uy(40, 440), ua(0, 6.28);
  constexpr int kN = 80;
  static std::array<Segment, kN> segs;
  static std::array<LineDescriptor, kN> desc_prev, desc_cur;
  static std::array<Eigen::Vector2d, kN> us, ue;
  static std::array<double, kN> w;
  static std::array<int, kN> match, assoc;
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector2d c(ux(rng), uy(rng));
    const Eigen::Vector2d d(std::cos(ua(rng)), std::sin(ua(rng)));
    segs[i].s = c - 20 * d;
    segs[i].e = c + 20 * d;
    segs[i].length = 40;
    us[i] = (segs[i].s - Eigen::Vector2d(320, 240)) / 460.0;
    ue[i] = (segs[i].e - Eigen::Vector2d(320, 240)) / 460.0;
    w[i] = 40;
  }
  // Manhattan-ish lines so that the VP estimator runs its full path (hypotheses, refinement, tracking).
  for (int i = 0; i < 30; ++i) {
    const double y = -0.3 + 0.02 * i;
    us[i] = {-0.2, y};
    ue[i] = {0.2, y + 0.001 * i};
  }
  static std::array<Segment, kN> pieces;
  plv::CameraModel cam;
  cam.width = 640;
  cam.height = 480;
  cam.fx = cam.fy = 460;
  cam.cx = 320;
  cam.cy = 240;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  static LineTracker tracker(cam, LineTrackerConfig{});
  VanishingPointEstimator vp;
  VpResult r;
  const LineMatcherConfig mc;
  for (int warm = 0; warm < 2; ++warm) {
    for (int i = 0; i < kN; ++i) compute_line_descriptor(img, segs[i], &desc_prev[i]);
    vp.estimate(us.data(), ue.data(), w.data(), kN, nullptr, &r, assoc.data());
  }
  alloc_counter::start();
  for (int frame = 0; frame < 20; ++frame) {
    for (int i = 0; i < kN; ++i) compute_line_descriptor(img, segs[i], &desc_cur[i]);
    match_lines(segs.data(), desc_prev.data(), kN, segs.data(), desc_cur.data(), kN, mc, match.data());
    tracker.update(segs.data(), desc_cur.data(), kN - frame, &R);  // some tracks missed, some new
    pieces = segs;
    merge_collinear_segments(pieces.data(), kN, LineDetectorConfig{});
    vp.estimate(us.data(), ue.data(), w.data(), kN, nullptr, &r, assoc.data());
  }
  EXPECT_EQ(alloc_counter::stop(), 0);
  EXPECT_GT(r.num_vps, 0);  // the work was real
  int matched = 0;
  for (int m : match) matched += m >= 0;
  EXPECT_GT(matched, kN / 2);
  EXPECT_GT(tracker.num_out(), kN / 2);
}

TEST(NoAlloc, LineDetectionAllocatesNothing) {
  // Our level-line detector, merging and selection on the reduced image as the front end runs them
  // (OpenCV's LSD, the comparison option, does allocate).
  const cv::Mat img = test::textured_image(752, 480, 5);
  cv::Mat level;
  cv::pyrDown(img, level);
  cv::pyrDown(level, level);
  static LineDetector det(752, 480, LineDetectorConfig{});
  LevelLineDetector regions(level.cols, level.rows);
  det.detect(img, &level);
  regions.detect(level);
  alloc_counter::start();
  int n = 0, m = 0;
  for (int frame = 0; frame < 10; ++frame) {
    n += det.detect(img, &level);
    m += regions.detect(level);
  }
  EXPECT_EQ(alloc_counter::stop(), 0);
  EXPECT_GT(n, 10 * 10);  // the work was real
  EXPECT_GT(m, 10 * 20);
}

}  // namespace
