// The front end on the real EuRoC clips (MH_05_difficult, V1_01_easy), each run once over all its
// frames with the gyro rotation prior (and once without, on the first 100 frames). Checks feature
// counts and track lengths, and geometric consistency against the ground-truth poses: epipolar
// distance of point tracks, three-view transfer of line tracks (or the rotation-only transfer when
// the camera does not translate), and VP directions under the ground-truth rotation, frame to frame
// and against each VP's first sighting in the world frame. The same bounds hold for both clips.
// Skips when ../shared/data/euroc is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "plv/drivers/euroc/dataset.hpp"
#include "plv/drivers/euroc/png_gray.hpp"
#include "plv/frontend/evaluation.hpp"
#include "plv/frontend/frontend.hpp"

namespace {

using namespace plv::frontend;
using plv::drivers::euroc::EurocSequence;

struct ClipRun {
  EurocSequence seq;
  std::vector<std::unique_ptr<FramePacket>> packets;
  std::vector<eval::CamPose> poses;
  std::vector<bool> has_pose;
};

std::string clip_dir(const std::string& clip) { return std::string(PLV_EUROC_DIR) + "/" + clip + "/mav0"; }

bool have_data(const std::string& clip) { return static_cast<bool>(std::ifstream(clip_dir(clip) + "/cam0/data.csv")); }

std::unique_ptr<ClipRun> make_run(const std::string& clip, bool prior, std::size_t max_frames) {
  auto r = std::make_unique<ClipRun>();
  std::string err;
  if (!r->seq.load(clip_dir(clip), &err)) {
    ADD_FAILURE() << err;
    return nullptr;
  }
  Frontend fe(r->seq.cam);
  const std::size_t n = std::min(max_frames, r->seq.images.size());
  r->poses.resize(n);
  r->has_pose.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const cv::Mat gray = cv::imread(r->seq.images[k].path, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) {
      ADD_FAILURE() << "cannot read " << r->seq.images[k].path;
      return nullptr;
    }
    Eigen::Matrix3d R;
    const bool has_prior = prior && r->seq.gyro_prior(k, &R);
    r->packets.push_back(std::make_unique<FramePacket>());
    fe.process(r->seq.images[k].t_ns, gray, has_prior ? &R : nullptr, r->packets.back().get());
    r->has_pose[k] = r->seq.camera_pose(k, &r->poses[k].R_G_C, &r->poses[k].p_C_in_G);
  }
  return r;
}

// One run per (clip, prior, length), shared by the tests.
const ClipRun* get_run(const std::string& clip, bool prior = true, std::size_t max_frames = 100000) {
  static std::map<std::string, std::unique_ptr<ClipRun>> cache;
  const std::string key = clip + (prior ? "+prior" : "-prior") + std::to_string(max_frames);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make_run(clip, prior, max_frames)).first;
  return it->second.get();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p / 100.0 * static_cast<double>(v.size())));
  return v[i];
}

const PointFeature* find_point(const FramePacket& p, std::uint64_t id) {
  for (int i = 0; i < p.num_points; ++i)
    if (p.points[i].track_id == id) return &p.points[i];
  return nullptr;
}
const LineFeature* find_line(const FramePacket& p, std::uint64_t id) {
  for (int i = 0; i < p.num_lines; ++i)
    if (p.lines[i].track_id == id) return &p.lines[i];
  return nullptr;
}

class Euroc : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!have_data(GetParam()))
      GTEST_SKIP() << "EuRoC clip not found at " << clip_dir(GetParam()) << " (../shared/data/euroc absent)";
    run_ = get_run(GetParam());
    ASSERT_NE(run_, nullptr);
    ASSERT_GE(run_->packets.size(), 50u);
    f_ = run_->seq.cam.focal();
  }
  const ClipRun* run_ = nullptr;
  double f_ = 0;
};

// Point tracks from k-1 to k: epipolar distance under the ground-truth relative pose when the
// baseline is over 2 cm, rotation-only transfer when it is under 1 mm (< 0.5 px of parallax at 1 m).
void point_errors(const ClipRun& r, double f, std::vector<double>* epi, std::vector<double>* rot) {
  for (std::size_t k = 1; k < r.packets.size(); ++k) {
    if (!r.has_pose[k] || !r.has_pose[k - 1]) continue;
    Eigen::Matrix3d R21;
    Eigen::Vector3d t21;
    eval::relative_pose(r.poses[k - 1], r.poses[k], &R21, &t21);
    const FramePacket& p = *r.packets[k];
    const FramePacket& q = *r.packets[k - 1];
    for (int i = 0; i < p.num_points; ++i) {
      if (p.points[i].age < 2) continue;
      const PointFeature* o = find_point(q, p.points[i].track_id);
      if (!o) {
        ADD_FAILURE() << "track " << p.points[i].track_id << " has age " << p.points[i].age << " but is not in frame "
                      << k - 1;
        continue;
      }
      if (t21.norm() > 0.02)
        epi->push_back(eval::epipolar_distance_px(o->uv, p.points[i].uv, R21, t21, f));
      else if (t21.norm() < 0.001)
        rot->push_back(eval::rotation_residual_px(o->uv, p.points[i].uv, R21, f));
    }
  }
}

TEST_P(Euroc, PointCountsAndTrackLengths) {
  const auto& pk = run_->packets;
  int frames_100 = 0;
  std::map<std::uint64_t, int> len;
  for (std::size_t k = 1; k < pk.size(); ++k) {
    int tracked = 0;
    for (int i = 0; i < pk[k]->num_points; ++i) {
      tracked += pk[k]->points[i].age >= 2;
      ++len[pk[k]->points[i].track_id];
      EXPECT_TRUE(run_->seq.cam.in_image(pk[k]->points[i].px.cast<double>()));
    }
    frames_100 += tracked >= 100;
  }
  const double frac = static_cast<double>(frames_100) / static_cast<double>(pk.size() - 1);
  EXPECT_GE(frac, 0.95) << "frames with >= 100 points tracked from the previous frame";
  double mean_len = 0;
  for (const auto& kv : len) mean_len += kv.second;
  mean_len /= static_cast<double>(len.size());
  EXPECT_GE(mean_len, 10.0) << "mean point track length [frames]";
  std::printf("[ figures  ] %s: frames with >= 100 tracked points %.3f, mean point track length %.1f frames\n",
              GetParam(), frac, mean_len);
}

TEST_P(Euroc, PointTracksAgreeWithGroundTruthMotion) {
  std::vector<double> epi, rot;
  point_errors(*run_, f_, &epi, &rot);
  ASSERT_GE(epi.size() + rot.size(), 1000u) << "too few checkable point pairs";
  std::printf(
      "[ figures  ] %s: epipolar distance median %.3f p95 %.3f p99.5 %.3f px (n=%zu); rotation-only "
      "median %.3f p95 %.3f px (n=%zu)\n",
      GetParam(), percentile(epi, 50), percentile(epi, 95), percentile(epi, 99.5), epi.size(), percentile(rot, 50),
      percentile(rot, 95), rot.size());
  if (!epi.empty()) {
    EXPECT_LT(percentile(epi, 50), 0.3) << "median epipolar distance [px]";
    // Without RANSAC (KLT alone) these come out near 0.65 and 3.0 px on MH_05.
    EXPECT_LT(percentile(epi, 95), 0.6) << "95th percentile epipolar distance [px]";
    EXPECT_LT(percentile(epi, 99.5), 2.0) << "outliers left by RANSAC";
  }
  if (rot.size() > 100) {
    EXPECT_LT(percentile(rot, 50), 0.5) << "median rotation-only residual [px]";
    EXPECT_LT(percentile(rot, 95), 2.5) << "95th percentile rotation-only residual [px]";
  }
}

TEST_P(Euroc, LineCountsAndMatching) {
  const auto& pk = run_->packets;
  int frames_30 = 0, frames_30_matched = 0;
  double frac_matched = 0;
  for (std::size_t k = 1; k < pk.size(); ++k) {
    int matched = 0;  // lines continuing a track (seen before, possibly a few frames ago)
    for (int i = 0; i < pk[k]->num_lines; ++i) matched += pk[k]->lines[i].age >= 2;
    frames_30 += pk[k]->num_lines >= 30;
    frames_30_matched += matched >= 30;
    frac_matched += pk[k]->num_lines > 0 ? static_cast<double>(matched) / pk[k]->num_lines : 0.0;
  }
  const double n = static_cast<double>(pk.size() - 1);
  std::printf("[ figures  ] %s: frames with >= 30 lines %.3f, with >= 30 matched %.3f, mean matched fraction %.3f\n",
              GetParam(), frames_30 / n, frames_30_matched / n, frac_matched / n);
  EXPECT_GE(frames_30 / n, 0.95) << "frames with >= 30 lines";
  EXPECT_GE(frames_30_matched / n, 0.9) << "frames with >= 30 lines matched to the previous frame";
  EXPECT_GE(frac_matched / n, 0.6) << "mean fraction of lines matched to the previous frame";
  // Track lengths [frames observed]: per track, and per observation (the length of the track each
  // line of each frame belongs to: what the estimator sees). Lines on a track must not repeat an id
  // within a frame, and ages count observations.
  std::map<std::uint64_t, int> len, last_age;
  for (std::size_t k = 0; k < pk.size(); ++k) {
    for (int i = 0; i < pk[k]->num_lines; ++i) {
      const LineFeature& l = pk[k]->lines[i];
      for (int j = 0; j < i; ++j) ASSERT_NE(pk[k]->lines[j].track_id, l.track_id) << "frame " << k;
      EXPECT_EQ(l.age, ++len[l.track_id]) << "track " << l.track_id << " frame " << k;
    }
  }
  std::vector<double> per_track, per_obs;
  for (const auto& kv : len) {
    per_track.push_back(kv.second);
    for (int i = 0; i < kv.second; ++i) per_obs.push_back(kv.second);
  }
  double mean_track = 0;
  for (double v : per_track) mean_track += v;
  mean_track /= static_cast<double>(per_track.size());
  std::printf(
      "[ figures  ] %s: line track length per track mean %.1f median %.0f p90 %.0f; per observation median %.0f "
      "p90 %.0f frames (%zu tracks, %zu frames)\n",
      GetParam(), mean_track, percentile(per_track, 50), percentile(per_track, 90), percentile(per_obs, 50),
      percentile(per_obs, 90), per_track.size(), pk.size());
  // Frame-to-frame matching alone gave a mean of 4.5 and a per-observation median well under 20 on
  // MH_05 (most tracks ended after one frame).
  EXPECT_GE(mean_track, 8.0) << "mean line track length [frames]";
  EXPECT_GE(percentile(per_obs, 50), 20.0) << "median track length per observed line [frames]";
}

// Line tracks: with translation, triangulate from frames k-4 and k and check the segment in k-2
// (a wrong match cannot satisfy three views); without translation, the rotation-only transfer.
// A control pairs each checked track with a different line of the same frame and must fail.
TEST_P(Euroc, LineTracksAgreeWithGroundTruthMotion) {
  const ClipRun& r = *run_;
  std::vector<double> three, rot, control;
  for (std::size_t k = 4; k < r.packets.size(); ++k) {
    if (!r.has_pose[k] || !r.has_pose[k - 2] || !r.has_pose[k - 4]) continue;
    const FramePacket& pc = *r.packets[k];
    const FramePacket& pb = *r.packets[k - 2];
    const FramePacket& pa = *r.packets[k - 4];
    const double base = (r.poses[k].p_C_in_G - r.poses[k - 4].p_C_in_G).norm();
    Eigen::Matrix3d R21;
    Eigen::Vector3d t21;
    eval::relative_pose(r.poses[k - 1], r.poses[k], &R21, &t21);
    const FramePacket& pp = *r.packets[k - 1];
    for (int i = 0; i < pc.num_lines; ++i) {
      const LineFeature& lc = pc.lines[i];
      // (A track may skip a frame or two, so it need not be in k-4 and k-2.)
      const LineFeature* la = lc.age >= 3 ? find_line(pa, lc.track_id) : nullptr;
      const LineFeature* lb = lc.age >= 2 ? find_line(pb, lc.track_id) : nullptr;
      if (base > 0.05 && la && lb) {
        double res = 0;
        if (eval::line_transfer_residual_px(la->uv_s, la->uv_e, r.poses[k - 4], lb->uv_s, lb->uv_e, r.poses[k - 2],
                                            lc.uv_s, lc.uv_e, r.poses[k], f_, 2.0, &res)) {
          three.push_back(res);
          const LineFeature& other = pb.lines[(i * 7 + 3) % pb.num_lines];
          if (other.track_id != lc.track_id &&
              eval::line_transfer_residual_px(la->uv_s, la->uv_e, r.poses[k - 4], other.uv_s, other.uv_e,
                                              r.poses[k - 2], lc.uv_s, lc.uv_e, r.poses[k], f_, 2.0, &res))
            control.push_back(res);
        }
      }
      const LineFeature* lp = lc.age >= 2 ? find_line(pp, lc.track_id) : nullptr;
      if (t21.norm() < 0.001 && lp) {
        rot.push_back(eval::line_rotation_residual_px(lp->uv_s, lp->uv_e, lc.uv_s, lc.uv_e, R21, f_));
      }
    }
  }
  ASSERT_GE(three.size() + rot.size(), 500u) << "too few checkable line tracks";
  std::printf(
      "[ figures  ] %s: line 3-view transfer median %.3f p90 %.3f px (n=%zu), control median %.1f px; "
      "rotation-only median %.3f p90 %.3f px (n=%zu)\n",
      GetParam(), percentile(three, 50), percentile(three, 90), three.size(), percentile(control, 50),
      percentile(rot, 50), percentile(rot, 90), rot.size());
  if (three.size() > 100) {
    EXPECT_LT(percentile(three, 50), 1.5) << "median three-view line transfer [px]";
    EXPECT_LT(percentile(three, 90), 4.0) << "90th percentile three-view line transfer [px]";
    EXPECT_GT(percentile(control, 50), 10.0) << "the check does not discriminate wrong pairs";
  }
  if (rot.size() > 100) {
    EXPECT_LT(percentile(rot, 50), 1.0) << "median rotation-only line transfer [px]";
    EXPECT_LT(percentile(rot, 90), 4.0) << "90th percentile rotation-only line transfer [px]";
  }
}

// Whole tracks: each track observed in at least 6 frames whose first and last observations are over
// 10 cm apart is triangulated from those two and every observation in between is checked against
// it. A track that switched to another line on the way fails this; the control (another line of
// the same frame in place of each intermediate observation) must fail it.
TEST_P(Euroc, WholeLineTracksAgreeWithGroundTruthMotion) {
  const ClipRun& r = *run_;
  struct Obs {
    std::size_t k;
    int i;
  };
  std::map<std::uint64_t, std::vector<Obs>> tracks;
  for (std::size_t k = 0; k < r.packets.size(); ++k)
    for (int i = 0; i < r.packets[k]->num_lines; ++i) tracks[r.packets[k]->lines[i].track_id].push_back({k, i});
  std::vector<double> res_all, worst_per_track, control;
  std::size_t checked_tracks = 0, long_tracks = 0;
  for (const auto& kv : tracks) {
    const std::vector<Obs>& o = kv.second;
    if (o.size() < 6) continue;
    ++long_tracks;
    const Obs a = o.front(), c = o.back();
    if (!r.has_pose[a.k] || !r.has_pose[c.k]) continue;
    if ((r.poses[c.k].p_C_in_G - r.poses[a.k].p_C_in_G).norm() < 0.10) continue;
    const LineFeature& la = r.packets[a.k]->lines[a.i];
    const LineFeature& lc = r.packets[c.k]->lines[c.i];
    double worst = -1;
    for (std::size_t m = 1; m + 1 < o.size(); ++m) {
      if (!r.has_pose[o[m].k]) continue;
      const FramePacket& pb = *r.packets[o[m].k];
      const LineFeature& lb = pb.lines[o[m].i];
      double res = 0;
      if (!eval::line_transfer_residual_px(la.uv_s, la.uv_e, r.poses[a.k], lb.uv_s, lb.uv_e, r.poses[o[m].k], lc.uv_s,
                                           lc.uv_e, r.poses[c.k], f_, 2.0, &res))
        break;  // the planes of a and c are too close: the track's line cannot be triangulated
      res_all.push_back(res);
      worst = std::max(worst, res);
      const LineFeature& other = pb.lines[(o[m].i * 7 + 3) % pb.num_lines];
      if (other.track_id != kv.first &&
          eval::line_transfer_residual_px(la.uv_s, la.uv_e, r.poses[a.k], other.uv_s, other.uv_e, r.poses[o[m].k],
                                          lc.uv_s, lc.uv_e, r.poses[c.k], f_, 2.0, &res))
        control.push_back(res);
    }
    if (worst >= 0) {
      worst_per_track.push_back(worst);
      ++checked_tracks;
    }
  }
  std::printf(
      "[ figures  ] %s: whole tracks (>= 6 frames, > 10 cm): %zu of %zu checked, observation residual median %.3f "
      "p90 %.3f p99 %.3f px (n=%zu), worst per track median %.3f p90 %.3f px, control median %.1f px\n",
      GetParam(), checked_tracks, long_tracks, percentile(res_all, 50), percentile(res_all, 90),
      percentile(res_all, 99), res_all.size(), percentile(worst_per_track, 50), percentile(worst_per_track, 90),
      percentile(control, 50));
  if (checked_tracks < 30) {
    std::printf("[ figures  ] %s: fewer than 30 checkable tracks (little translation), whole-track check not applied\n",
                GetParam());
    return;
  }
  // Measured (MH_05): median 1.8, p90 6.8 px, worst per track median 4.0 px; frame-to-frame tracking
  // alone gave 1.5 / 6.3 / 3.3 px on its shorter tracks, so these figures reflect the quarter-
  // resolution endpoints and edges that are not fixed 3D lines (silhouettes), not identity switches.
  // Opening the gates (60 deg, 60 px, no descriptor test) fails these bounds.
  EXPECT_LT(percentile(res_all, 50), 2.5) << "median residual of intermediate observations [px]";
  EXPECT_LT(percentile(res_all, 90), 10.0) << "90th percentile residual of intermediate observations [px]";
  EXPECT_LT(percentile(worst_per_track, 50), 6.0) << "median over tracks of the worst observation [px]";
  EXPECT_GT(percentile(control, 50), 10.0) << "the check does not discriminate wrong lines";
}

TEST_P(Euroc, VanishingPointsAgreeWithGroundTruthRotation) {
  const ClipRun& r = *run_;
  std::vector<double> f2f, world;
  std::map<std::uint32_t, Eigen::Vector3d> first;
  int frames_with_vp = 0;
  for (std::size_t k = 0; k < r.packets.size(); ++k) {
    const FramePacket& p = *r.packets[k];
    frames_with_vp += p.num_vps > 0;
    for (int v = 0; v < p.num_vps; ++v) {
      const VanishingPoint& vp = p.vps[v];
      EXPECT_NEAR(vp.dir_C.norm(), 1.0, 1e-9);
      // Its lines are in the packet and point back to it.
      for (int j = 0; j < vp.num_lines; ++j) {
        const LineFeature* l = find_line(p, vp.line_ids[j]);
        ASSERT_NE(l, nullptr);
        EXPECT_EQ(l->vp, v);
      }
      if (!r.has_pose[k]) continue;
      const Eigen::Vector3d dG = r.poses[k].R_G_C * vp.dir_C;
      const auto it = first.find(vp.id);
      if (it == first.end())
        first[vp.id] = dG;
      else
        world.push_back(eval::axis_angle_deg(it->second, dG));
      if (k == 0 || !r.has_pose[k - 1]) continue;
      const FramePacket& q = *r.packets[k - 1];
      for (int u = 0; u < q.num_vps; ++u) {
        if (q.vps[u].id != vp.id) continue;
        Eigen::Matrix3d R21;
        Eigen::Vector3d t21;
        eval::relative_pose(r.poses[k - 1], r.poses[k], &R21, &t21);
        f2f.push_back(eval::axis_angle_deg(R21 * q.vps[u].dir_C, vp.dir_C));
        EXPECT_GT((R21 * q.vps[u].dir_C).dot(vp.dir_C), 0.0) << "VP " << vp.id << " flipped sign at frame " << k;
      }
    }
  }
  const double frac_vp = static_cast<double>(frames_with_vp) / static_cast<double>(r.packets.size());
  std::printf(
      "[ figures  ] %s: frames with a VP %.3f; VP angle frame to frame median %.3f p95 %.3f deg (n=%zu), "
      "to first sighting median %.3f p95 %.3f deg (n=%zu)\n",
      GetParam(), frac_vp, percentile(f2f, 50), percentile(f2f, 95), f2f.size(), percentile(world, 50),
      percentile(world, 95), world.size());
  EXPECT_GE(frac_vp, 0.8);
  ASSERT_GE(f2f.size(), 50u);
  EXPECT_LT(percentile(f2f, 50), 1.0) << "median VP angle error frame to frame [deg]";
  EXPECT_LT(percentile(f2f, 95), 3.0) << "95th percentile VP angle error frame to frame [deg]";
  EXPECT_LT(percentile(world, 50), 2.0) << "median VP drift from its first sighting [deg]";
  EXPECT_LT(percentile(world, 95), 5.0) << "95th percentile VP drift from its first sighting [deg]";
}

// Without the gyro prior (KLT and the line predictor start at the previous positions) the points
// still track and agree with the ground truth.
TEST_P(Euroc, PointsWithoutRotationPrior) {
  const ClipRun* r = get_run(GetParam(), false, 100);
  ASSERT_NE(r, nullptr);
  std::vector<double> epi, rot;
  point_errors(*r, f_, &epi, &rot);
  ASSERT_GE(epi.size() + rot.size(), 1000u);
  std::printf(
      "[ figures  ] %s, no prior, 100 frames: epipolar p95 %.3f p99.5 %.3f px (n=%zu); rotation-only p95 "
      "%.3f px (n=%zu)\n",
      GetParam(), percentile(epi, 95), percentile(epi, 99.5), epi.size(), percentile(rot, 95), rot.size());
  if (!epi.empty()) {
    EXPECT_LT(percentile(epi, 95), 0.6);
    EXPECT_LT(percentile(epi, 99.5), 2.5);
  }
  if (rot.size() > 100) {
    EXPECT_LT(percentile(rot, 95), 2.5);
  }
  int frames_100 = 0;
  for (std::size_t k = 1; k < r->packets.size(); ++k) {
    int tracked = 0;
    for (int i = 0; i < r->packets[k]->num_points; ++i) tracked += r->packets[k]->points[i].age >= 2;
    frames_100 += tracked >= 100;
  }
  EXPECT_GE(static_cast<double>(frames_100) / static_cast<double>(r->packets.size() - 1), 0.95);
}

// The replay's PNG decoder (plv/drivers/euroc/png_gray.hpp, libpng, every target) against cv::imread.
TEST_P(Euroc, PngReaderMatchesImread) {
  const auto& images = run_->seq.images;
  for (std::size_t k = 0; k < images.size(); k += images.size() / 7 + 1) {
    const cv::Mat ref = cv::imread(images[k].path, cv::IMREAD_UNCHANGED);
    cv::Mat ours;
    std::string err;
    ASSERT_TRUE(plv::drivers::euroc::read_png_gray8(images[k].path, &ours, &err)) << err;
    ASSERT_EQ(ref.type(), CV_8UC1) << images[k].path;
    ASSERT_EQ(ours.size(), ref.size());
    EXPECT_EQ(cv::countNonZero(ours != ref), 0) << images[k].path;
  }
}

INSTANTIATE_TEST_SUITE_P(Clips, Euroc, ::testing::Values("MH_05_difficult_clip", "V1_01_easy_clip"),
                         [](const ::testing::TestParamInfo<const char*>& clip) {
                           return std::string(clip.param).substr(0, 5);
                         });

}  // namespace
