#include "plv/frontend/frontend.hpp"

#include <Eigen/Geometry>
#include <chrono>
#include <ctime>

#include "plv/frontend/undistort.hpp"

namespace plv::frontend {
namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}
}  // namespace

Frontend::Frontend(const CameraModel& cam, const FrontendConfig& cfg)
    : cam_(cam),
      cfg_(cfg),
      points_(cam, cfg.points),
      detector_(cam.width, cam.height, cfg.lines),
      lines_(cam, cfg.tracks),
      vp_(cfg.vps) {}

void Frontend::process(std::int64_t t_ns, const cv::Mat& gray, const Eigen::Matrix3d* R_cur_prev, FramePacket* out) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_ms();
  out->clear(t_ns);
  points_.track(gray, R_cur_prev, out);
  const auto t1 = std::chrono::steady_clock::now();
  const double c1 = cpu_ms();
  times_.points_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  times_.points_cpu_ms = c1 - c0;
  times_.lines_ms = times_.vps_ms = times_.lines_cpu_ms = times_.vps_cpu_ms = 0.0;
  if (cfg_.enable_lines) {
    track_lines(gray, R_cur_prev, out);
    times_.lines_ms = ms_since(t1);
    const double c2 = cpu_ms();
    times_.lines_cpu_ms = c2 - c1;
    if (cfg_.enable_vps) {
      const auto t2 = std::chrono::steady_clock::now();
      find_vps(R_cur_prev, out);
      times_.vps_ms = ms_since(t2);
      times_.vps_cpu_ms = cpu_ms() - c2;
    }
  }
  times_.total_ms = ms_since(t0);
  times_.total_cpu_ms = cpu_ms() - c0;
}

void Frontend::track_lines(const cv::Mat& gray, const Eigen::Matrix3d* R_cur_prev, FramePacket* out) {
  // LSD on the point tracker's pyramid level when it has that level (no second reduction).
  const double c0 = cpu_ms();
  const int nd = detector_.detect(gray, points_.pyramid_level(detector_.config().level));
  const double c1 = cpu_ms();
  // Keep the segments whose endpoints undistort; describe them.
  int nc = 0;
  for (int i = 0; i < nd; ++i) {
    const Segment& s = detector_.segments()[i];
    if (!undistort_segment(cam_, s.s, s.e, &cur_uv_s_[nc], &cur_uv_e_[nc])) continue;
    compute_line_descriptor(gray, s, &cur_desc_[nc], cfg_.descriptor_samples);
    if (!cur_desc_[nc].valid) continue;
    cur_segs_[nc] = s;
    ++nc;
  }
  const double c2 = cpu_ms();
  const int no = lines_.update(cur_segs_.data(), cur_desc_.data(), nc, R_cur_prev);
  times_.lsd_cpu_ms = c1 - c0;
  times_.describe_cpu_ms = c2 - c1;
  times_.track_cpu_ms = cpu_ms() - c2;
  out->num_lines = no;
  num_line_matches_ = 0;
  for (int k = 0; k < no; ++k) {
    const TrackedLine& t = lines_.out()[k];
    LineFeature& lf = out->lines[k];
    lf.track_id = t.id;
    lf.age = t.age;
    lf.uv_s = cur_uv_s_[t.index];
    lf.uv_e = cur_uv_e_[t.index];
    lf.px_s = cur_segs_[t.index].s.cast<float>();
    lf.px_e = cur_segs_[t.index].e.cast<float>();
    lf.vp = -1;
    out_len_[k] = cur_segs_[t.index].length;
    num_line_matches_ += t.age > 1;
  }
}

void Frontend::find_vps(const Eigen::Matrix3d* R_cur_prev, FramePacket* out) {
  const int n = out->num_lines;
  for (int i = 0; i < n; ++i) {
    vp_s_[i] = out->lines[i].uv_s;
    vp_e_[i] = out->lines[i].uv_e;
    vp_w_[i] = out_len_[i];
  }
  VpResult r;
  vp_.estimate(vp_s_.data(), vp_e_.data(), vp_w_.data(), n, R_cur_prev, &r, assoc_.data());
  out->num_vps = r.num_vps;
  for (int v = 0; v < r.num_vps; ++v) {
    VanishingPoint& vp = out->vps[v];
    vp.id = r.id[v];
    vp.dir_C = r.dir[v];
    vp.sigma_rad = r.sigma_rad[v];
    vp.num_lines = 0;
  }
  for (int i = 0; i < n; ++i) {
    const int v = assoc_[i];
    out->lines[i].vp = v;
    if (v >= 0) {
      VanishingPoint& vp = out->vps[v];
      vp.line_ids[vp.num_lines++] = out->lines[i].track_id;
    }
  }
}

}  // namespace plv::frontend
