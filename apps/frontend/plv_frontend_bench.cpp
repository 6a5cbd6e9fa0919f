// plv_frontend_bench: the vision front end over a EuRoC sequence (single thread).
//
//   plv_frontend_bench [--seq MAV0_DIR] [--no-prior] [--no-lines] [--no-vps] [--frames N] [--alloc-breakdown]
//                      [--png OUT_DIR --png-from A --png-to B] [tuning options, see --help]
//
// Prints per-stage wall time (mean / p99 / max over frames; image decoding excluded), feature counts,
// track lengths, ground-truth consistency (epipolar distance of point tracks, three-view transfer of
// line tracks, VP angle errors) and heap allocations per frame (all of them OpenCV's: the front end's
// own code does not allocate in steady state, see tests/frontend/test_no_alloc.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/video/tracking.hpp>
#include "plv/cli/cli.hpp"
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/frontend/evaluation.hpp"
#include "plv/frontend/frontend.hpp"
#include "plv/platform/alloc_counter.hpp"

namespace {

using plv::frontend::FramePacket;
namespace ev = plv::frontend::eval;

struct Stats {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  }
  double pct(double p) const {
    if (v.empty()) return 0.0;
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    const std::size_t i =
        std::min(s.size() - 1, static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(s.size())) - 1));
    return s[i];
  }
  double max() const { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
};

void print_stat(const char* name, const Stats& s, const char* unit) {
  std::printf("  %-34s mean %8.3f  median %8.3f  p90 %8.3f  p95 %8.3f  p99 %8.3f  max %8.3f %s  (n=%zu)\n", name,
              s.mean(), s.pct(50), s.pct(90), s.pct(95), s.pct(99), s.max(), unit, s.v.size());
}

const plv::frontend::LineFeature* find_line(const FramePacket& p, std::uint64_t id) {
  for (int i = 0; i < p.num_lines; ++i)
    if (p.lines[i].track_id == id) return &p.lines[i];
  return nullptr;
}
const plv::frontend::VanishingPoint* find_vp(const FramePacket& p, std::uint32_t id) {
  for (int i = 0; i < p.num_vps; ++i)
    if (p.vps[i].id == id) return &p.vps[i];
  return nullptr;
}

bool draw(const cv::Mat& gray, const FramePacket& p, const plv::CameraModel& cam, const std::string& path) {
  cv::Mat img;
  cv::cvtColor(gray, img, cv::COLOR_GRAY2BGR);
  const cv::Scalar green(0, 200, 0), blue(255, 80, 0), red(0, 0, 255);
  for (int i = 0; i < p.num_lines; ++i) {
    const auto& l = p.lines[i];
    cv::line(img, cv::Point2f(l.px_s.x(), l.px_s.y()), cv::Point2f(l.px_e.x(), l.px_e.y()), l.vp >= 0 ? red : blue, 2,
             cv::LINE_AA);
  }
  for (int i = 0; i < p.num_points; ++i) {
    const auto& q = p.points[i];
    cv::circle(img, cv::Point2f(q.px.x(), q.px.y()), 3, green, 1, cv::LINE_AA);
  }
  const cv::Point2f c(static_cast<float>(cam.cx), static_cast<float>(cam.cy));
  for (int v = 0; v < p.num_vps; ++v) {
    const Eigen::Vector3d& d = p.vps[v].dir_C;
    // Inside the image: a cross at the VP; otherwise an arrow from the centre towards it.
    bool drawn = false;
    if (d.z() > 1e-3) {
      const Eigen::Vector2d px = cam.pixel_from_normalised(d.hnormalized());
      if (cam.in_image(px)) {
        cv::drawMarker(img, cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y())), red, cv::MARKER_CROSS,
                       20, 2);
        drawn = true;
      }
    }
    if (!drawn) {
      const Eigen::Vector2d dir = d.head<2>().normalized() * (d.z() < 0 ? -1.0 : 1.0);
      cv::arrowedLine(img, c, c + cv::Point2f(static_cast<float>(60 * dir.x()), static_cast<float>(60 * dir.y())), red,
                      2);
    }
  }
  char txt[160];
  std::snprintf(txt, sizeof txt, "points %d  lines %d  vps %d", p.num_points, p.num_lines, p.num_vps);
  cv::putText(img, txt, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
  return cv::imwrite(path, img);
}

}  // namespace

// Heap allocations of each OpenCV call the front end makes, on warm buffers shaped as in the front
// end, averaged over frames (frames k-1, k of the sequence).
void alloc_breakdown(const plv::drivers::euroc::EurocSequence& s, std::size_t nf,
                     const plv::frontend::FrontendConfig& cfg) {
  const auto count = [](const auto& fn) {
    plv::platform::alloc_counter::start();
    fn();
    return static_cast<double>(plv::platform::alloc_counter::stop());
  };
  std::map<std::string, Stats> st;
  std::vector<cv::Mat> prev_pyr, cur_pyr;
  std::vector<cv::Point2f> p0, p1, u0, u1;
  std::vector<unsigned char> status, inl;
  std::vector<float> err;
  std::vector<cv::KeyPoint> kps;
  std::vector<cv::Vec4f> segs;
  p0.reserve(256);
  p1.reserve(256);
  status.reserve(256);
  err.reserve(256);
  inl.reserve(256);
  kps.reserve(8192);
  segs.reserve(4096);
  const cv::Size win(cfg.points.klt_window, cfg.points.klt_window);
  const int levels = cfg.points.klt_levels;
  // The line detector reuses the KLT pyramid's level (no pyrDown of its own).
  const cv::Ptr<cv::LineSegmentDetector> lsd = cv::createLineSegmentDetector(
      cv::LSD_REFINE_NONE, cfg.lines.lsd_scale, 0.6, cfg.lines.lsd_quant, 22.5, 0.0, 0.7, cfg.lines.lsd_bins);
  for (std::size_t k = 0; k < nf; ++k) {
    const cv::Mat gray = cv::imread(s.images[k].path, cv::IMREAD_GRAYSCALE);
    st["buildOpticalFlowPyramid"].add(count([&] { cv::buildOpticalFlowPyramid(gray, cur_pyr, win, levels, true); }));
    st["FAST"].add(count([&] { cv::FAST(gray, kps, 15, true); }));
    if (k > 0) {
      p0.clear();
      for (std::size_t i = 0; i < kps.size() && p0.size() < 150; i += 3) p0.push_back(kps[i].pt);
      p1 = p0;
      st["calcOpticalFlowPyrLK"].add(count([&] {
        cv::calcOpticalFlowPyrLK(prev_pyr, cur_pyr, p0, p1, status, err, win, levels,
                                 cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 15, 0.03),
                                 cv::OPTFLOW_USE_INITIAL_FLOW);
      }));
      inl.assign(p0.size(), 1);
      st["findFundamentalMat (RANSAC)"].add(
          count([&] { cv::findFundamentalMat(p0, p1, cv::FM_RANSAC, 1.0, 0.99, 200, inl); }));
    }
    const cv::Mat& level = cur_pyr[2 * static_cast<std::size_t>(std::min(cfg.lines.level, levels))];
    st["LineSegmentDetector::detect"].add(count([&] { lsd->detect(level, segs); }));
    std::swap(prev_pyr, cur_pyr);
  }
  std::printf("heap allocations per call (OpenCV, warm buffers):\n");
  for (const auto& kv : st) print_stat(kv.first.c_str(), kv.second, "");
}

namespace {

struct BenchOptions {
  std::string seq = std::string(PLV_EUROC_DIR) + "/MH_05_difficult_clip/mav0";
  std::string png_dir;
  int png_from = 0, png_to = -1, max_frames = -1;  ///< -1: to the end / all frames
  bool use_prior = true;
  bool alloc_breakdown = false;
  plv::frontend::FrontendConfig cfg;
};

/// std::nullopt: parsed into o. Otherwise the exit status (0 after --help, 2 on a bad command line).
std::optional<int> parse(int argc, char** argv, BenchOptions& o) {
  namespace cli = plv::cli;
  CLI::App app{
      "Runs the vision front end over a EuRoC / ASL sequence on one thread and prints per-stage wall and CPU "
      "time (image decoding excluded), feature counts, track lengths, ground-truth consistency (epipolar "
      "distance of point tracks, three-view transfer of line tracks, VP angle errors) and heap allocations per "
      "frame; optionally annotated PNGs (points green, lines blue, VPs and their lines red). docs/frontend.md.",
      "plv_frontend_bench"};
  cli::setup(app);
  auto& c = o.cfg;
  app.add_option("--seq", o.seq, "the sequence's mav0 folder")->check(CLI::ExistingDirectory)->type_name("MAV0");
  app.add_flag(
      "--no-prior", [&o](std::int64_t) { o.use_prior = false; }, "no gyro rotation prior (vision only)");
  app.add_flag(
      "--no-lines", [&c](std::int64_t) { c.enable_lines = false; }, "no line features");
  app.add_flag(
      "--no-vps", [&c](std::int64_t) { c.enable_vps = false; }, "no vanishing points");
  app.add_option("--frames", o.max_frames, "process only the first N frames (default: all)")
      ->transform(cli::integer(1, std::numeric_limits<int>::max()))
      ->default_str("")
      ->type_name("N");
  app.add_flag("--alloc-breakdown", o.alloc_breakdown,
               "also count OpenCV's heap allocations per call over the first 50 frames");
  app.add_option("--png", o.png_dir, "write annotated frames DIR/frame_NNNN.png (DIR is created if missing)")
      ->type_name("DIR");
  app.add_option("--png-from", o.png_from, "first frame index written with --png")
      ->transform(cli::integer(0, std::numeric_limits<int>::max()))
      ->type_name("A");
  app.add_option("--png-to", o.png_to, "last frame index written with --png (default: the last frame)")
      ->transform(cli::integer(0, std::numeric_limits<int>::max()))
      ->default_str("")
      ->type_name("B");
  const std::string tuning = "Tuning (defaults: FrontendConfig, docs/frontend.md)";
  const auto add = [&](const char* name, auto& var, const char* what, const CLI::Validator& v, const char* type) {
    app.add_option(name, var, what)->transform(v)->type_name(type)->group(tuning);
  };
  add("--max-points", c.points.max_points, "point tracks kept per frame (at most the packet's capacity)",
      cli::integer(1, plv::frontend::kMaxPoints), "N");
  add("--redetect-below", c.points.redetect_below, "detect new corners when fewer tracks survive",
      cli::integer(0, plv::frontend::kMaxPoints), "N");
  add("--klt-levels", c.points.klt_levels,
      "KLT pyramid levels above the full image (the coarsest level must still hold the KLT window)",
      cli::integer(0, 16), "N");
  add("--klt-window", c.points.klt_window, "KLT window [px] (OpenCV needs more than 2)", cli::integer(3, 255), "PX");
  add("--klt-iterations", c.points.klt_iterations, "KLT iterations per level", cli::integer(1, 1000), "N");
  add("--lsd-level", c.lines.level, "pyramid level the line detector runs on (0 = full resolution; it has 0..3)",
      cli::integer(0, 3), "L");
  add("--max-lines", c.tracks.max_lines, "lines output per frame (at most the packet's capacity)",
      cli::integer(1, plv::frontend::kMaxLines), "N");
  add("--lsd-quant", c.lines.lsd_quant, "gradient quantisation bound of the line detector [grey levels]",
      cli::real(0.0, 255.0, cli::End::kOpen), "Q");
  app.add_flag("--opencv-lsd", c.lines.opencv_lsd, "OpenCV's LSD instead of our level-line detector")->group(tuning);
  app.add_flag(
         "--no-merge", [&c](std::int64_t) { c.lines.merge_gap_px = -1.0; }, "do not merge collinear line pieces")
      ->group(tuning);
  add("--rematch-distance", c.tracks.rematch_descriptor_distance,
      "descriptor distance bound of the re-match step (L2 of unit vectors: 0..2)", cli::real(0.0, 2.0), "D");
  add("--rematch-perp", c.tracks.rematch_perp_px, "endpoint-to-line gate of the re-match step [px]", cli::positive(),
      "PX");
  add("--max-perp", c.tracks.matcher.max_perp_px, "endpoint-to-line gate of the frame-to-frame matcher [px]",
      cli::positive(), "PX");
  add("--max-misses", c.tracks.max_misses, "frames a line track may go unobserved before removal",
      cli::integer(0, 10000), "N");
  add("--min-length", c.lines.min_length_px, "shortest line kept, after merging [full-resolution px]",
      cli::real(0.0, std::numeric_limits<double>::infinity()), "PX");
  add("--desc-samples", c.descriptor_samples, "samples along a segment for its descriptor (at least 2 are taken)",
      cli::integer(2, 10000), "N");
  add("--vp-hypotheses", c.vps.hypotheses, "two-line hypotheses for the first VP of a frame", cli::integer(1, 100000),
      "N");
  if (const auto rc = cli::parse(app, argc, argv)) return rc;
  if (o.png_to >= 0 && o.png_to < o.png_from) {
    std::fprintf(stderr, "plv_frontend_bench: --png-to %d is before --png-from %d\n", o.png_to, o.png_from);
    return 2;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  BenchOptions opt;
  if (const auto rc = parse(argc, argv, opt)) return *rc;
  const std::string& seq = opt.seq;
  const std::string& png_dir = opt.png_dir;
  const int png_from = opt.png_from, png_to = opt.png_to, max_frames = opt.max_frames;
  const bool use_prior = opt.use_prior;
  const std::size_t alloc_breakdown_frames = opt.alloc_breakdown ? 50 : 0;
  const plv::frontend::FrontendConfig& cfg = opt.cfg;
  plv::drivers::euroc::EurocSequence s;
  std::string err;
  if (!s.load(seq, &err)) {
    std::fprintf(stderr, "plv_frontend_bench: cannot load %s: %s\n", seq.c_str(), err.c_str());
    return 1;
  }
  // The coarsest KLT level must still hold the KLT window (OpenCV would track nothing useful there).
  const int coarsest = std::min(s.cam.width, s.cam.height) >> std::min(cfg.points.klt_levels, 30);
  if (coarsest < cfg.points.klt_window) {
    std::fprintf(stderr,
                 "plv_frontend_bench: --klt-levels %d: the coarsest level of a %dx%d image is %d px, smaller than "
                 "the %d px KLT window\n",
                 cfg.points.klt_levels, s.cam.width, s.cam.height, coarsest, cfg.points.klt_window);
    return 2;
  }
  if (!png_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(png_dir, ec);
    if (ec) {
      std::fprintf(stderr, "plv_frontend_bench: cannot create %s: %s\n", png_dir.c_str(), ec.message().c_str());
      return 1;
    }
  }
  const std::size_t nf =
      max_frames > 0 ? std::min(s.images.size(), static_cast<std::size_t>(max_frames)) : s.images.size();
  std::printf("sequence %s: %zu frames, %dx%d, gyro prior %s\n", seq.c_str(), nf, s.cam.width, s.cam.height,
              use_prior ? "on" : "off");

  cv::setNumThreads(1);  // single thread: OpenCV's parallel_for would spread KLT and LSD
  auto fe = std::make_unique<plv::frontend::Frontend>(s.cam, cfg);
  std::vector<std::unique_ptr<FramePacket>> ring;  // the last 5 packets
  for (int i = 0; i < 5; ++i) ring.push_back(std::make_unique<FramePacket>());
  std::vector<ev::CamPose> poses(nf);
  std::vector<bool> has_pose(nf, false);
  Stats c_lsd, c_desc, c_track, c_pts, c_lines, c_vps, c_total, t_pts, t_lines, t_vps, t_total, n_pts, n_tracked,
      n_lines, n_matched, n_vps, n_vp_lines, allocs;
  Stats epi, rot_res, line3, line_rot, vp_f2f, vp_world;
  std::map<std::uint64_t, int> point_len, line_len;
  std::map<std::uint32_t, Eigen::Vector3d> vp_world_first;
  const double f = s.cam.focal();
  for (std::size_t k = 0; k < nf; ++k) {
    const cv::Mat gray = cv::imread(s.images[k].path, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) {
      std::fprintf(stderr, "cannot read %s\n", s.images[k].path.c_str());
      return 1;
    }
    has_pose[k] = s.camera_pose(k, &poses[k].R_G_C, &poses[k].p_C_in_G);
    Eigen::Matrix3d R_prior;
    const bool prior = use_prior && s.gyro_prior(k, &R_prior);
    FramePacket& p = *ring[k % 5];
    plv::platform::alloc_counter::start();
    fe->process(s.images[k].t_ns, gray, prior ? &R_prior : nullptr, &p);
    const long frame_allocs = plv::platform::alloc_counter::stop();
    const auto& tm = fe->times();
    if (k > 0) {  // the first frame only detects
      allocs.add(static_cast<double>(frame_allocs));
      t_pts.add(tm.points_ms);
      t_lines.add(tm.lines_ms);
      t_vps.add(tm.vps_ms);
      t_total.add(tm.total_ms);
      c_pts.add(tm.points_cpu_ms);
      c_lines.add(tm.lines_cpu_ms);
      c_lsd.add(tm.lsd_cpu_ms);
      c_desc.add(tm.describe_cpu_ms);
      c_track.add(tm.track_cpu_ms);
      c_vps.add(tm.vps_cpu_ms);
      c_total.add(tm.total_cpu_ms);
    }
    int tracked = 0, matched = 0, vp_lines = 0;
    for (int i = 0; i < p.num_points; ++i) {
      ++point_len[p.points[i].track_id];
      if (p.points[i].age >= 2) ++tracked;
    }
    for (int i = 0; i < p.num_lines; ++i) {
      ++line_len[p.lines[i].track_id];
      if (p.lines[i].age >= 2) ++matched;
      if (p.lines[i].vp >= 0) ++vp_lines;
    }
    n_pts.add(p.num_points);
    n_tracked.add(tracked);
    n_lines.add(p.num_lines);
    n_matched.add(matched);
    n_vps.add(p.num_vps);
    n_vp_lines.add(vp_lines);

    if (k >= 1 && has_pose[k] && has_pose[k - 1]) {
      const FramePacket& q = *ring[(k - 1) % 5];
      Eigen::Matrix3d R21;
      Eigen::Vector3d t21;
      ev::relative_pose(poses[k - 1], poses[k], &R21, &t21);
      const double base = t21.norm();
      // Points tracked from k-1.
      for (int i = 0; i < p.num_points; ++i) {
        if (p.points[i].age < 2) continue;
        for (int j = 0; j < q.num_points; ++j) {
          if (q.points[j].track_id != p.points[i].track_id) continue;
          if (base > 0.02)
            epi.add(ev::epipolar_distance_px(q.points[j].uv, p.points[i].uv, R21, t21, f));
          else if (base < 0.001)
            rot_res.add(ev::rotation_residual_px(q.points[j].uv, p.points[i].uv, R21, f));
          break;
        }
      }
      // Lines: rotation-only check for negligible baselines (1 mm: < 0.5 px of parallax at 1 m).
      if (base < 0.001) {
        for (int i = 0; i < p.num_lines; ++i) {
          const auto* l0 = p.lines[i].age >= 2 ? find_line(q, p.lines[i].track_id) : nullptr;
          if (l0)
            line_rot.add(ev::line_rotation_residual_px(l0->uv_s, l0->uv_e, p.lines[i].uv_s, p.lines[i].uv_e, R21, f));
        }
      }
      // VPs frame to frame.
      for (int v = 0; v < p.num_vps; ++v) {
        const auto* v0 = find_vp(q, p.vps[v].id);
        if (v0) vp_f2f.add(ev::axis_angle_deg(R21 * v0->dir_C, p.vps[v].dir_C));
      }
    }
    if (has_pose[k]) {
      for (int v = 0; v < p.num_vps; ++v) {
        const Eigen::Vector3d dG = poses[k].R_G_C * p.vps[v].dir_C;
        const auto it = vp_world_first.find(p.vps[v].id);
        if (it == vp_world_first.end())
          vp_world_first[p.vps[v].id] = dG;
        else
          vp_world.add(ev::axis_angle_deg(it->second, dG));
      }
    }
    // Lines over four frames: triangulate from k-4 and k, check in k-2.
    if (k >= 4 && has_pose[k] && has_pose[k - 2] && has_pose[k - 4]) {
      const FramePacket& pa = *ring[(k - 4) % 5];
      const FramePacket& pb = *ring[(k - 2) % 5];
      for (int i = 0; i < p.num_lines; ++i) {
        if (p.lines[i].age < 5) continue;
        const auto* la = find_line(pa, p.lines[i].track_id);
        const auto* lb = find_line(pb, p.lines[i].track_id);
        double r = 0;
        if (la && lb && (poses[k].p_C_in_G - poses[k - 4].p_C_in_G).norm() > 0.05 &&
            ev::line_transfer_residual_px(la->uv_s, la->uv_e, poses[k - 4], lb->uv_s, lb->uv_e, poses[k - 2],
                                          p.lines[i].uv_s, p.lines[i].uv_e, poses[k], f, 2.0, &r))
          line3.add(r);
      }
    }
    if (!png_dir.empty() && static_cast<int>(k) >= png_from && (png_to < 0 || static_cast<int>(k) <= png_to)) {
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%04zu.png", k);
      if (!draw(gray, p, s.cam, png_dir + name)) {
        std::fprintf(stderr, "plv_frontend_bench: cannot write %s%s\n", png_dir.c_str(), name);
        return 1;
      }
    }
  }
  Stats plen, llen, llen_obs;
  for (const auto& kv : point_len) plen.add(kv.second);
  for (const auto& kv : line_len) {
    llen.add(kv.second);
    for (int i = 0; i < kv.second; ++i) llen_obs.add(kv.second);  // once per observation
  }
  std::printf("wall time per frame [ms], single thread, frames 1..%zu:\n", nf - 1);
  print_stat("points (pyramid, KLT, RANSAC, FAST)", t_pts, "ms");
  print_stat("lines (LSD, descriptor, matching)", t_lines, "ms");
  print_stat("vanishing points", t_vps, "ms");
  print_stat("total", t_total, "ms");
  std::printf("thread CPU time per frame [ms] (excludes preemption by other processes):\n");
  print_stat("points", c_pts, "ms");
  print_stat("lines", c_lines, "ms");
  print_stat("  of which LSD (+ merge)", c_lsd, "ms");
  print_stat("  of which undistort + describe", c_desc, "ms");
  print_stat("  of which tracking", c_track, "ms");
  print_stat("vanishing points", c_vps, "ms");
  print_stat("total", c_total, "ms");
  print_stat("heap allocations (OpenCV)", allocs, "");
  std::printf("counts per frame:\n");
  print_stat("points", n_pts, "");
  print_stat("points tracked from previous", n_tracked, "");
  print_stat("lines", n_lines, "");
  print_stat("lines continuing a track", n_matched, "");
  print_stat("VPs", n_vps, "");
  print_stat("lines with a VP", n_vp_lines, "");
  std::printf("track lengths [frames observed], all tracks (and weighted by observations):\n");
  print_stat("point tracks", plen, "");
  print_stat("line tracks", llen, "");
  print_stat("line track of each observation", llen_obs, "");
  std::printf("ground-truth consistency:\n");
  print_stat("point epipolar distance (b>2cm)", epi, "px");
  print_stat("point rotation residual (b<1mm)", rot_res, "px");
  print_stat("line 3-view transfer (k-4,k-2,k)", line3, "px");
  print_stat("line rotation residual (b<1mm)", line_rot, "px");
  print_stat("VP angle frame to frame", vp_f2f, "deg");
  print_stat("VP angle to first sighting (G)", vp_world, "deg");
  if (alloc_breakdown_frames > 0) alloc_breakdown(s, std::min(nf, alloc_breakdown_frames), cfg);
  return 0;
}
