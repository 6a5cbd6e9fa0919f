// Line tracks over frames: ids kept while a line is matched, kept across missed frames (up to
// max_misses) and moved by the rotation prior meanwhile, new ids for new lines, the output cap
// preferring tracked lines, a new track retiring the missed one it duplicates; and the detector's
// merging of collinear pieces.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>
#include <vector>

#include "plv/frontend/line_detector.hpp"
#include "plv/frontend/line_tracker.hpp"
#include "synthetic_image.hpp"

namespace {

using namespace plv::frontend;
using plv::CameraModel;

CameraModel pinhole() {
  CameraModel c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 450;
  c.cx = 320;
  c.cy = 240;
  return c;
}

Segment make(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  Segment s;
  s.s = a;
  s.e = b;
  s.length = (b - a).norm();
  return s;
}

// A grid of 30 segments on one textured image with their descriptors.
struct Frame {
  cv::Mat img = test::textured_image(640, 480, 5);
  std::vector<Segment> segs;
  std::vector<LineDescriptor> desc;
  Frame() {
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 5; ++j) {
        const Eigen::Vector2d c(70.0 + 95.0 * i, 60.0 + 85.0 * j);
        const double a = 0.37 * (i * 5 + j);
        const Eigen::Vector2d d(std::cos(a), std::sin(a));
        segs.push_back(make(c - 30 * d, c + 30 * d));
      }
    desc.resize(segs.size());
    for (std::size_t i = 0; i < segs.size(); ++i) compute_line_descriptor(img, segs[i], &desc[i]);
  }
};

std::map<int, std::uint64_t> ids_by_index(const LineTracker& t) {
  std::map<int, std::uint64_t> m;
  for (int k = 0; k < t.num_out(); ++k) m[t.out()[k].index] = t.out()[k].id;
  return m;
}

TEST(LineTracker, KeepsIdsAndCountsObservations) {
  LineTracker t(pinhole(), LineTrackerConfig{});
  const Frame f;
  const int n = static_cast<int>(f.segs.size());
  ASSERT_EQ(t.update(f.segs.data(), f.desc.data(), n, nullptr), n);
  const auto ids0 = ids_by_index(t);
  for (int frame = 2; frame <= 5; ++frame) {
    ASSERT_EQ(t.update(f.segs.data(), f.desc.data(), n, nullptr), n);
    for (int k = 0; k < t.num_out(); ++k) {
      const TrackedLine& o = t.out()[k];
      EXPECT_EQ(o.id, ids0.at(o.index));
      EXPECT_EQ(o.age, frame);
      EXPECT_EQ(o.gap, 0);
    }
  }
}

TEST(LineTracker, SurvivesMissedFramesUpToTheLimitAndFollowsThePrior) {
  LineTrackerConfig cfg;
  cfg.max_misses = 2;
  const CameraModel cam = pinhole();
  LineTracker t(cam, cfg);
  const Frame f;
  const int n = static_cast<int>(f.segs.size());
  t.update(f.segs.data(), f.desc.data(), n, nullptr);
  const auto ids0 = ids_by_index(t);
  // The camera yaws 1 degree per frame; segment 0 is missing for two frames, then reappears where
  // the rotation carried it (other segments are reported at their old places: within the gates).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const auto rotate = [&](const Eigen::Vector2d& px, int times) {
    Eigen::Vector3d x((px.x() - cam.cx) / cam.fx, (px.y() - cam.cy) / cam.fy, 1.0);
    for (int i = 0; i < times; ++i) x = R * x;
    return Eigen::Vector2d(cam.fx * x.x() / x.z() + cam.cx, cam.fy * x.y() / x.z() + cam.cy);
  };
  for (int frame = 1; frame <= 2; ++frame) t.update(f.segs.data() + 1, f.desc.data() + 1, n - 1, &R);
  std::vector<Segment> s3 = f.segs;
  s3[0] = make(rotate(f.segs[0].s, 3), rotate(f.segs[0].e, 3));
  ASSERT_GT((s3[0].s - f.segs[0].s).norm(), 15.0) << "test premise: the prediction matters";
  t.update(s3.data(), f.desc.data(), n, &R);
  bool found = false;
  for (int k = 0; k < t.num_out(); ++k) {
    if (t.out()[k].index != 0) continue;
    found = true;
    EXPECT_EQ(t.out()[k].id, ids0.at(0));
    EXPECT_EQ(t.out()[k].age, 2);
    EXPECT_EQ(t.out()[k].gap, 2);
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(t.num_revived(), 1);

  // Missed three times with max_misses = 2: gone, a new id.
  LineTracker u(cam, cfg);
  u.update(f.segs.data(), f.desc.data(), n, nullptr);
  const auto idu = ids_by_index(u);
  for (int frame = 1; frame <= 3; ++frame) u.update(f.segs.data() + 1, f.desc.data() + 1, n - 1, nullptr);
  u.update(f.segs.data(), f.desc.data(), n, nullptr);
  for (int k = 0; k < u.num_out(); ++k)
    if (u.out()[k].index == 0) {
      EXPECT_NE(u.out()[k].id, idu.at(0));
      EXPECT_EQ(u.out()[k].age, 1);
    }
}

TEST(LineTracker, NewLinesGetNewIdsAndTheCapPrefersTrackedLines) {
  LineTrackerConfig cfg;
  cfg.max_lines = 20;
  LineTracker t(pinhole(), cfg);
  const Frame f;
  // Frame 1: segments 10..29 (20 of them) start tracks.
  t.update(f.segs.data() + 10, f.desc.data() + 10, 20, nullptr);
  // Frame 2: all 30, the new ones (0..9) listed first (longest first in real use): the cap of 20
  // keeps the 20 tracked ones.
  t.update(f.segs.data(), f.desc.data(), 30, nullptr);
  ASSERT_EQ(t.num_out(), 20);
  for (int k = 0; k < t.num_out(); ++k) {
    EXPECT_GE(t.out()[k].index, 10);
    EXPECT_EQ(t.out()[k].age, 2);
  }
}

TEST(LineTracker, DifferentAppearanceStartsANewTrackAndRetiresTheOld) {
  LineTracker t(pinhole(), LineTrackerConfig{});
  const Frame f;
  const int n = static_cast<int>(f.segs.size());
  t.update(f.segs.data(), f.desc.data(), n, nullptr);
  const auto ids0 = ids_by_index(t);
  const int live0 = t.num_live();
  // Segment 3 keeps its place but now lies on a clean step edge along it (bright on its right):
  // too different to continue its track.
  cv::Mat other(480, 640, CV_8UC1, cv::Scalar(30));
  const Eigen::Vector2d mid = 0.5 * (f.segs[3].s + f.segs[3].e);
  const Eigen::Vector2d dir = (f.segs[3].e - f.segs[3].s).normalized();
  const Eigen::Vector2d nrm(-dir.y(), dir.x());
  for (int y = 0; y < other.rows; ++y)
    for (int x = 0; x < other.cols; ++x)
      if ((Eigen::Vector2d(x, y) - mid).dot(nrm) < 0) other.at<unsigned char>(y, x) = 230;
  std::vector<LineDescriptor> d = f.desc;
  compute_line_descriptor(other, f.segs[3], &d[3]);
  ASSERT_TRUE(d[3].valid);
  ASSERT_GT(descriptor_distance(d[3], f.desc[3]), LineTrackerConfig{}.rematch_descriptor_distance) << "premise";
  t.update(f.segs.data(), d.data(), n, nullptr);
  const auto ids1 = ids_by_index(t);
  EXPECT_NE(ids1.at(3), ids0.at(3));
  EXPECT_EQ(ids1.at(4), ids0.at(4));
  EXPECT_EQ(t.num_live(), live0) << "the missed old track of segment 3 was retired, not kept as a duplicate";
}

TEST(LineDetectorMerge, JoinsCollinearPiecesOnly) {
  LineDetectorConfig cfg;
  std::vector<Segment> s = {
      make({98, 100}, {200, 100}),     // 0: the longest piece
      make({208, 100.8}, {260, 101}),  // continues 0 after an 8 px gap, 1 px off its line
      make({265, 101}, {290, 101.2}),  // continues the merged extent (5 px gap)
      make({40, 99.5}, {95, 99.5}),    // before 0, 5 px gap
      make({100, 110}, {200, 110}),    // parallel, 10 px away: not merged
      make({300, 100}, {340, 100}),    // 10 px past the chain's end at 290 (gap 10 <= 12): merged
      make({200, 100}, {100, 100}),    // reversed direction (the other side's gradient): not merged
      make({120, 100}, {190, 104}),    // 3.3 deg off: not merged
  };
  const int merged = merge_collinear_segments(s.data(), static_cast<int>(s.size()), cfg);
  EXPECT_EQ(merged, 4);
  int alive = 0;
  for (const Segment& g : s) alive += g.length > 0;
  EXPECT_EQ(alive, 4);
  // The merged one spans 40 .. 340 on the line y = 100.
  const Segment& m = s[0];
  EXPECT_NEAR(m.s.x(), 40.0, 1e-9);
  EXPECT_NEAR(m.e.x(), 340.0, 1e-9);
  EXPECT_NEAR(m.s.y(), 100.0, 1e-9);
  EXPECT_NEAR(m.length, 300.0, 1e-9);
  cfg.merge_gap_px = -1.0;
  std::vector<Segment> t = {make({100, 100}, {200, 100}), make({201, 100}, {260, 100})};
  EXPECT_EQ(merge_collinear_segments(t.data(), 2, cfg), 0);
}

}  // namespace
