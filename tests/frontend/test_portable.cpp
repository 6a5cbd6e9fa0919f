// The whole front end on a few real frames, on every target (the aarch64 build runs it under
// qemu-aarch64), with frames read by the EuRoC driver's PNG decoder (libpng: the target has no imgcodecs).
// Two kinds of checks:
//  - invariants every build must satisfy: counts (points tracked, lines, lines continuing tracks,
//    VPs) and agreement of point tracks with the ground-truth motion;
//  - agreement with the host's output, stored in data/portable_golden.txt (written by the host build
//    with PLV_WRITE_PORTABLE_GOLDEN=1, see docs/frontend.md): per-frame counts within 5 % (at least
//    3), VP directions of the same id within 0.5 deg, and for the first 10 points and 6 lines of
//    each frame that both runs have (same track id), positions within 0.05 px for 90 % and 1 px
//    for all. Bit-identical output is not expected: OpenCV's SIMD paths and libm differ per
//    architecture, and LSD's region growing can flip on a last-bit difference.
// Skips when ../shared/data/euroc is absent.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "plv/drivers/euroc/dataset.hpp"
#include "plv/drivers/euroc/png_gray.hpp"
#include "plv/frontend/evaluation.hpp"
#include "plv/frontend/frontend.hpp"

namespace {

using namespace plv::frontend;
using plv::drivers::euroc::EurocSequence;

constexpr int kFrames = 6;
struct Clip {
  const char* name;
  std::size_t first;  // a stretch with motion and structure
};
constexpr Clip kClips[] = {{"MH_05_difficult_clip", 150}, {"V1_01_easy_clip", 40}};
// gtest prints parameters into the test names ctest shows.
void PrintTo(const Clip& c, std::ostream* os) { *os << c.name << " from frame " << c.first; }

std::string clip_dir(const std::string& clip) { return std::string(PLV_EUROC_DIR) + "/" + clip + "/mav0"; }

struct ClipOutput {
  std::vector<std::unique_ptr<FramePacket>> packets;
  std::vector<eval::CamPose> poses;
  std::vector<bool> has_pose;
  double f = 0;
};

bool run_clip(const Clip& c, ClipOutput* r, std::string* err) {
  EurocSequence seq;
  if (!seq.load(clip_dir(c.name), err)) return false;
  if (seq.images.size() < c.first + kFrames) {
    *err = "clip too short";
    return false;
  }
  auto fe = std::make_unique<Frontend>(seq.cam);
  r->f = seq.cam.focal();
  for (std::size_t k = c.first; k < c.first + kFrames; ++k) {
    cv::Mat gray;
    if (!plv::drivers::euroc::read_png_gray8(seq.images[k].path, &gray, err)) return false;
    Eigen::Matrix3d R;
    const bool prior = k > c.first && seq.gyro_prior(k, &R);
    r->packets.push_back(std::make_unique<FramePacket>());
    fe->process(seq.images[k].t_ns, gray, prior ? &R : nullptr, r->packets.back().get());
    eval::CamPose p;
    r->has_pose.push_back(seq.camera_pose(k, &p.R_G_C, &p.p_C_in_G));
    r->poses.push_back(p);
  }
  return true;
}

// The golden file: one record per line, "<clip> <frame> <kind> values...".
std::string describe(const std::string& clip, const ClipOutput& r) {
  std::ostringstream o;
  o.precision(9);
  for (int k = 0; k < kFrames; ++k) {
    const FramePacket& p = *r.packets[k];
    int tracked = 0, cont = 0;
    for (int i = 0; i < p.num_points; ++i) tracked += p.points[i].age > 1;
    for (int i = 0; i < p.num_lines; ++i) cont += p.lines[i].age > 1;
    o << clip << ' ' << k << " counts " << p.num_points << ' ' << tracked << ' ' << p.num_lines << ' ' << cont << ' '
      << p.num_vps << '\n';
    for (int v = 0; v < p.num_vps; ++v)
      o << clip << ' ' << k << " vp " << p.vps[v].id << ' ' << p.vps[v].dir_C.x() << ' ' << p.vps[v].dir_C.y() << ' '
        << p.vps[v].dir_C.z() << '\n';
    for (int i = 0; i < std::min(10, p.num_points); ++i)
      o << clip << ' ' << k << " pt " << p.points[i].track_id << ' ' << p.points[i].uv.x() << ' ' << p.points[i].uv.y()
        << '\n';
    for (int i = 0; i < std::min(6, p.num_lines); ++i)
      o << clip << ' ' << k << " ln " << p.lines[i].track_id << ' ' << p.lines[i].uv_s.x() << ' ' << p.lines[i].uv_s.y()
        << ' ' << p.lines[i].uv_e.x() << ' ' << p.lines[i].uv_e.y() << '\n';
  }
  return o.str();
}

class Portable : public ::testing::TestWithParam<Clip> {};

TEST_P(Portable, InvariantsAndHostAgreement) {
  const Clip c = GetParam();
  if (!std::ifstream(clip_dir(c.name) + "/cam0/data.csv"))
    GTEST_SKIP() << "EuRoC clip not found at " << clip_dir(c.name) << " (../shared/data/euroc absent)";
  ClipOutput r;
  std::string err;
  ASSERT_TRUE(run_clip(c, &r, &err)) << err;

  // Invariants.
  std::vector<double> epi;
  for (int k = 1; k < kFrames; ++k) {
    const FramePacket& p = *r.packets[k];
    const FramePacket& q = *r.packets[k - 1];
    int tracked = 0, cont = 0;
    for (int i = 0; i < p.num_points; ++i) tracked += p.points[i].age > 1;
    for (int i = 0; i < p.num_lines; ++i) cont += p.lines[i].age > 1;
    EXPECT_GE(tracked, 100) << c.name << " frame " << k;
    EXPECT_GE(p.num_lines, 30) << c.name << " frame " << k;
    EXPECT_GE(cont, 30) << c.name << " frame " << k;
    EXPECT_GE(p.num_vps, 1) << c.name << " frame " << k;
    if (!r.has_pose[k] || !r.has_pose[k - 1]) continue;
    Eigen::Matrix3d R21;
    Eigen::Vector3d t21;
    eval::relative_pose(r.poses[k - 1], r.poses[k], &R21, &t21);
    for (int i = 0; i < p.num_points; ++i)
      for (int j = 0; j < q.num_points; ++j)
        if (q.points[j].track_id == p.points[i].track_id) {
          epi.push_back(t21.norm() > 0.005 ? eval::epipolar_distance_px(q.points[j].uv, p.points[i].uv, R21, t21, r.f)
                                           : eval::rotation_residual_px(q.points[j].uv, p.points[i].uv, R21, r.f));
          break;
        }
  }
  ASSERT_GE(epi.size(), 400u);
  std::sort(epi.begin(), epi.end());
  EXPECT_LT(epi[epi.size() / 2], 0.5) << "median point residual under the ground-truth motion [px]";

  // Agreement with the host.
  const std::string mine = describe(c.name, r);
  if (std::getenv("PLV_WRITE_PORTABLE_GOLDEN") != nullptr) {
    std::ofstream(PLV_PORTABLE_GOLDEN, std::ios::app) << mine;
    std::printf("[ golden   ] %s appended to %s\n", c.name, PLV_PORTABLE_GOLDEN);
    return;
  }
  std::ifstream gf(PLV_PORTABLE_GOLDEN);
  ASSERT_TRUE(gf) << "cannot open " << PLV_PORTABLE_GOLDEN;
  // key "frame kind id" -> values
  std::map<std::string, std::vector<double>> golden, ours;
  const auto parse = [&](std::istream& in, std::map<std::string, std::vector<double>>* m) {
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string clip, kind;
      int k = 0;
      ls >> clip >> k >> kind;
      if (clip != c.name) continue;
      std::string key = std::to_string(k) + ' ' + kind;
      if (kind != "counts") {
        std::string id;
        ls >> id;
        key += ' ' + id;
      }
      std::vector<double> v;
      double x;
      while (ls >> x) v.push_back(x);
      (*m)[key] = v;
    }
  };
  parse(gf, &golden);
  std::istringstream ms(mine);
  parse(ms, &ours);
  ASSERT_FALSE(golden.empty()) << "no golden records for " << c.name;
  std::vector<double> pt_px, ln_px;
  int found = 0, expected = 0;
  double vp_max = 0;
  for (const auto& [key, g] : golden) {
    const std::string kind = key.substr(key.find(' ') + 1, 2);
    const auto it = ours.find(key);
    if (kind == "co") {
      ASSERT_NE(it, ours.end()) << key;
      for (std::size_t i = 0; i < g.size(); ++i)
        EXPECT_LE(std::abs(it->second[i] - g[i]), std::max(3.0, 0.05 * g[i])) << c.name << " " << key << " field " << i;
      continue;
    }
    ++expected;
    if (it == ours.end()) continue;
    ++found;
    const std::vector<double>& o = it->second;
    if (kind == "vp") {
      const double ang = std::acos(std::min(1.0, std::abs(Eigen::Vector3d(g[0], g[1], g[2])
                                                              .normalized()
                                                              .dot(Eigen::Vector3d(o[0], o[1], o[2]).normalized())))) *
                         180.0 / M_PI;
      vp_max = std::max(vp_max, ang);
      EXPECT_LT(ang, 0.5) << c.name << " " << key;
    } else if (kind == "pt") {
      pt_px.push_back(r.f * std::hypot(o[0] - g[0], o[1] - g[1]));
    } else if (kind == "ln") {
      ln_px.push_back(r.f * std::max(std::hypot(o[0] - g[0], o[1] - g[1]), std::hypot(o[2] - g[2], o[3] - g[3])));
    }
  }
  std::sort(pt_px.begin(), pt_px.end());
  std::sort(ln_px.begin(), ln_px.end());
  const auto p90 = [](const std::vector<double>& v) { return v.empty() ? 0.0 : v[(v.size() * 9) / 10]; };
  std::printf(
      "[ figures  ] %s: %d of %d host points/lines/VPs found by id; point diff p90 %.2g max %.2g px, line "
      "endpoint diff p90 %.2g max %.2g px, VP max %.2g deg\n",
      c.name, found, expected, p90(pt_px), pt_px.empty() ? 0.0 : pt_px.back(), p90(ln_px),
      ln_px.empty() ? 0.0 : ln_px.back(), vp_max);
  EXPECT_GE(found, (expected * 8) / 10) << "most of the host's tracks exist here with the same ids";
  EXPECT_LE(p90(pt_px), 0.05);
  EXPECT_LE(pt_px.empty() ? 0.0 : pt_px.back(), 1.0);
  EXPECT_LE(p90(ln_px), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Clips, Portable, ::testing::ValuesIn(kClips), [](const ::testing::TestParamInfo<Clip>& i) {
  return std::string(i.param.name).substr(0, 5);
});

}  // namespace
