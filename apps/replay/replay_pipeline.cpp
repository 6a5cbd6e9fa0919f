#include "replay_pipeline.hpp"

#include "vio_config.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <opencv2/core.hpp>

#include "plv/drivers/euroc/replay_source.hpp"
#include "plv/estimator/filter.hpp"
#include "plv/frontend/estimator_adapter.hpp"
#include "plv/frontend/frontend.hpp"
#include "plv/init/static_init.hpp"
#include "plv/sim/monte_carlo.hpp"

namespace plv::replay {
namespace {

using plv::drivers::euroc::EurocCameraSource;
using plv::drivers::euroc::EurocImuSource;
using plv::drivers::euroc::EurocSequence;
using plv::drivers::euroc::ReplayPacer;
using plv::platform::SourceStatus;
using Clock = std::chrono::steady_clock;
using FilterT = plv::Filter<kReplayWindow>;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

plv::ImuSample to_estimator(const plv::platform::ImuSample& s) {
  plv::ImuSample o;
  o.t_ns = s.stamp_ns;
  o.gyro_rad_s = Vec3(s.gyro_rad_s[0], s.gyro_rad_s[1], s.gyro_rad_s[2]);
  o.accel_m_s2 = Vec3(s.accel_m_s2[0], s.accel_m_s2[1], s.accel_m_s2[2]);
  return o;
}

/// Median pixel motion of the point tracks of `cur` that were in `prev` (0 if none).
double median_disparity_px(const plv::frontend::FramePacket& prev, const plv::frontend::FramePacket& cur) {
  std::array<double, plv::frontend::kMaxPoints> d{};
  int n = 0;
  for (int i = 0; i < cur.num_points; ++i) {
    for (int j = 0; j < prev.num_points; ++j) {
      if (prev.points[j].track_id == cur.points[i].track_id) {
        d[n++] = static_cast<double>((cur.points[i].px - prev.points[j].px).norm());
        break;
      }
    }
  }
  if (n == 0) return 0.0;
  std::nth_element(d.begin(), d.begin() + n / 2, d.begin() + n);
  return d[n / 2];
}

/// Everything one frame carries from the front end to the filter (buffered until initialization).
struct PendingFrame {
  std::int64_t t_ns = 0;
  int num_points = 0, num_lines = 0;
  std::array<PointObservation, plv::frontend::kMaxPoints> points;
  std::array<LineObservation, plv::frontend::kMaxLines> lines;
  FrameTiming timing;
};

class Pipeline {
 public:
  Pipeline(const EurocSequence& seq, const ReplayOptions& opt, const plv::sim::Variant& v)
      : seq_(seq),
        opt_(opt),
        pacer_(opt.realtime),
        imu_src_(seq, &pacer_, 0),
        cam_src_(seq, &pacer_, 0),
        filter_(std::make_unique<FilterT>(filter_config(seq, v))),
        image_(cam_src_.max_image_bytes()),
        prev_pkt_(std::make_unique<plv::frontend::FramePacket>()),
        pkt_(std::make_unique<plv::frontend::FramePacket>()) {
    fe_ = std::make_unique<plv::frontend::Frontend>(seq.cam, frontend_config(seq, v));
  }

  ReplayResult run(const std::function<void(std::size_t, std::size_t, const plv::eval::Trajectory&)>& progress) {
    ReplayResult& r = res_;
    const std::size_t total = opt_.max_frames > 0
                                  ? std::min(seq_.images.size(), static_cast<std::size_t>(opt_.max_frames))
                                  : seq_.images.size();
    r.est.reserve(total);
    r.timing.reserve(total);
    for (std::size_t k = 0; k < total;) {
      plv::platform::ImageMeta meta;
      const auto t0 = Clock::now();
      const SourceStatus st = cam_src_.read({image_.data(), image_.size()}, &meta, 1'000'000'000);
      if (st == SourceStatus::kTimeout) continue;
      if (st == SourceStatus::kEnd) break;
      if (st == SourceStatus::kError) {
        r.message = cam_src_.last_error();
        return finish(false);
      }
      k = cam_src_.last_index() + 1;
      ++r.frames_read;
      auto frame = std::make_unique<PendingFrame>();
      frame->t_ns = meta.stamp_ns;
      frame->timing.t_ns = meta.stamp_ns;
      frame->timing.decode_ms = ms_since(t0);
      const auto t_imu = Clock::now();
      feed_imu_until(meta.stamp_ns);
      const double imu_ms = ms_since(t_imu);
      // Front end with the gyro rotation prior from the previous frame (bias: the filter's, or the
      // initializer's window mean before the filter runs).
      Eigen::Matrix3d R_cur_prev;
      const bool have_prior = gyro_prior(meta.stamp_ns, &R_cur_prev);
      const cv::Mat gray(static_cast<int>(meta.height), static_cast<int>(meta.width), CV_8UC1, image_.data(),
                         meta.stride);
      fe_->process(meta.stamp_ns, gray, have_prior ? &R_cur_prev : nullptr, pkt_.get());
      const plv::frontend::StageTimes& ft = fe_->times();
      frame->timing.points_ms = ft.points_ms;
      frame->timing.lines_ms = ft.lines_ms;
      frame->timing.vps_ms = ft.vps_ms;
      frame->timing.frontend_ms = ft.total_ms;
      frame->num_points = plv::frontend::to_point_observations(*pkt_, frame->points.data(), plv::frontend::kMaxPoints);
      frame->num_lines = plv::frontend::to_line_observations(*pkt_, frame->lines.data(), plv::frontend::kMaxLines);
      const double disparity = have_prev_pkt_ ? median_disparity_px(*prev_pkt_, *pkt_) : 0.0;
      std::swap(prev_pkt_, pkt_);
      have_prev_pkt_ = true;
      prev_frame_t_ = meta.stamp_ns;
      if (!filter_->initialized()) {
        frame->timing.backend_ms = imu_ms;
        if (!try_initialize(std::move(frame), disparity)) {
          if (!r.message.empty()) return finish(false);
          continue;
        }
      } else {
        const auto t_be = Clock::now();
        add_frame(*frame);
        frame->timing.backend_ms = imu_ms + ms_since(t_be);
        record(frame->timing);
      }
      if (progress) progress(k, total, r.est);
    }
    if (!filter_->initialized() && r.frames_static_hold == 0) {
      r.message = opt_.init == InitMode::kStatic ? "static initialization never succeeded: " + init_reason_
                                                 : "no frame inside the ground truth to initialize from";
      return finish(false);
    }
    return finish(true);
  }

 private:
  ReplayResult finish(bool ok) {
    ReplayResult& r = res_;
    r.ok = ok;
    const FilterStats& s = filter_->stats();
    r.frames_dropped = cam_src_.stats().dropped + seq_.log.missing_frames;
    r.imu_dropped = imu_src_.stats().dropped + s.imu_rejected_total();
    r.tracks_used = s.tracks_used;
    r.lines_used = s.lines_used;
    r.vp_rows = s.vp_rows;
    r.updates = s.updates;
    r.update_failures = s.update_failures;
    r.tracks_too_short = s.tracks_too_short;
    r.tracks_chi2 = s.tracks_chi2;
    for (auto g : s.tracks_geometry) r.tracks_geometry += g;
    r.lines_chi2 = s.lines_chi2;
    for (auto g : s.lines_geometry) r.lines_geometry += g;
    r.warnings = seq_.log.messages;
    if (cam_src_.stats().dropped > 0) r.warnings.emplace_back(cam_src_.last_error());
    return r;
  }

  /// Every IMU sample stamped at or before t goes to the filter (or the initializer's buffer).
  void feed_imu_until(std::int64_t t) {
    for (;;) {
      if (!have_pending_) {
        const SourceStatus st = imu_src_.read(&pending_, 1'000'000'000);
        if (st == SourceStatus::kTimeout) continue;
        if (st != SourceStatus::kOk) return;
        have_pending_ = true;
      }
      if (pending_.stamp_ns > t) return;
      have_pending_ = false;
      const plv::ImuSample s = to_estimator(pending_);
      recent_imu_.push_back(s);
      if (filter_->initialized()) {
        filter_->add_imu(s);
      } else {
        init_.add_imu(s);
        pre_init_imu_.push_back(s);
      }
    }
  }

  /// R_Ck_Ck-1 from the gyro samples since the previous frame; the samples are then forgotten.
  bool gyro_prior(std::int64_t t, Eigen::Matrix3d* R_cur_prev) {
    if (prev_frame_t_ == 0 || recent_imu_.empty()) {
      keep_last_imu();
      return false;
    }
    const Vec3 b_g = filter_->initialized() ? filter_->imu().b_g : bias_guess_;
    Mat3 R = Mat3::Identity();  // R_Iprev_Icur
    std::int64_t tk = prev_frame_t_;
    for (std::size_t i = 0; i < recent_imu_.size(); ++i) {
      const plv::ImuSample& s = recent_imu_[i];
      const std::int64_t te = std::min(s.t_ns, t);
      if (te <= tk) continue;
      R = R * so3::Exp((s.gyro_rad_s - b_g) * ns_to_s(te - tk));
      tk = te;
    }
    keep_last_imu();
    *R_cur_prev = seq_.cam.R_I_C.transpose() * R.transpose() * seq_.cam.R_I_C;
    return true;
  }

  void keep_last_imu() {
    if (recent_imu_.size() > 1) recent_imu_.erase(recent_imu_.begin(), recent_imu_.end() - 1);
  }

  void add_frame(const PendingFrame& f) {
    filter_->add_frame(f.t_ns, f.points.data(), f.num_points, f.lines.data(), f.num_lines);
    const ImuState& x = filter_->imu();
    plv::eval::StampedPose p;
    p.t_ns = f.t_ns;
    p.R_W_I = x.R_G_I;
    p.p_I_in_W = x.p_I_in_G;
    res_.est.push_back(p);
  }

  void record(const FrameTiming& t) {
    FrameTiming x = t;
    x.total_ms = x.decode_ms + x.frontend_ms + x.backend_ms;
    res_.timing.push_back(x);
  }

  /// Returns true once the filter runs (buffered frames were fed to it). On a fatal problem sets
  /// res_.message and returns false.
  bool try_initialize(std::unique_ptr<PendingFrame> frame, double disparity) {
    ImuState x0;
    Mat<15, 15> P0;
    if (opt_.init == InitMode::kGroundTruth) {
      plv::drivers::euroc::GroundTruthState g;
      if (!interpolate_state(seq_.gt, frame->t_ns, plv::drivers::euroc::kMaxGroundTruthGapNs, &g)) {
        ++res_.frames_before_init;
        init_reason_ = "frame outside the ground truth";
        return false;
      }
      x0.t_ns = frame->t_ns;
      x0.R_G_I = g.q_G_I.toRotationMatrix();
      x0.p_I_in_G = g.p_I_in_G;
      x0.v_I_in_G = g.v_I_in_G;
      x0.b_g = g.b_g;
      x0.b_a = g.b_a;
      // Ground truth is good but not perfect: the estimated biases and the Vicon-camera time alignment.
      P0 = plv::init::groundtruth_prior(0.01, 0.05, 1e-3, 0.005, 0.05);
      start_filter(x0, P0);
      buffered_.clear();
      buffered_.push_back(std::move(frame));
      flush_buffered();
      return true;
    }
    init_.add_frame(frame->t_ns, disparity);
    buffered_.push_back(std::move(frame));
    const std::int64_t t_now = buffered_.back()->t_ns;
    const plv::init::StaticInitResult r = init_.try_initialize(t_now);
    if (r.status == plv::init::StaticInitStatus::kOk) {
      // At rest (IMU and images): hold the static estimate (zero velocity, position at the origin,
      // attitude and gyro bias from the window) and start the filter when the platform moves, from the
      // last standstill estimate (as OpenVINS's static initializer waits for motion).
      last_static_ = r;
      have_static_ = true;
      bias_guess_ = r.x0.b_g;
      for (const auto& f : buffered_) {
        plv::eval::StampedPose p;
        p.t_ns = f->t_ns;
        p.R_W_I = r.x0.R_G_I;
        res_.est.push_back(p);
        FrameTiming t = f->timing;
        record(t);
        ++res_.frames_static_hold;
      }
      last_static_t_ = t_now;
      buffered_.clear();
      // Only the samples from the newest held frame on are needed to start the filter later.
      while (pre_init_imu_.size() > 1 && pre_init_imu_[1].t_ns <= t_now) pre_init_imu_.erase(pre_init_imu_.begin());
      return false;
    }
    if (have_static_) {
      ImuState x_start = last_static_.x0;
      x_start.t_ns = last_static_t_;
      start_filter(x_start, last_static_.P0);
      flush_buffered();
      return true;
    }
    // Frames older than the window can no longer be part of the standstill: they are dropped.
    const std::int64_t t_window = t_now - s_to_ns(plv::init::StaticInitConfig{}.window_s);
    while (buffered_.size() > 1 && buffered_.front()->t_ns < t_window) {
      buffered_.erase(buffered_.begin());
      ++res_.frames_before_init;
    }
    init_reason_ = plv::init::to_string(r.status);
    return false;
  }

  void start_filter(const ImuState& x0, const Mat<15, 15>& P0) {
    res_.t_init_ns = x0.t_ns;
    filter_->initialize(x0, P0);
    // The newest sample at or before t0 (propagation's left end), then every later one.
    std::size_t first = 0;
    for (std::size_t i = 0; i < pre_init_imu_.size(); ++i) {
      if (pre_init_imu_[i].t_ns <= x0.t_ns) first = i;
    }
    for (std::size_t i = first; i < pre_init_imu_.size(); ++i) filter_->add_imu(pre_init_imu_[i]);
    pre_init_imu_.clear();
  }

  void flush_buffered() {
    for (const auto& f : buffered_) {
      const auto t_be = Clock::now();
      add_frame(*f);
      FrameTiming t = f->timing;
      t.backend_ms += ms_since(t_be);
      record(t);
    }
    buffered_.clear();
  }

  const EurocSequence& seq_;
  ReplayOptions opt_;
  ReplayPacer pacer_;
  EurocImuSource imu_src_;
  EurocCameraSource cam_src_;
  std::unique_ptr<FilterT> filter_;
  std::unique_ptr<plv::frontend::Frontend> fe_;
  std::vector<std::uint8_t> image_;
  std::unique_ptr<plv::frontend::FramePacket> prev_pkt_, pkt_;
  bool have_prev_pkt_ = false;
  std::int64_t prev_frame_t_ = 0;
  plv::platform::ImuSample pending_;
  bool have_pending_ = false;
  std::vector<plv::ImuSample> recent_imu_, pre_init_imu_;
  plv::init::StaticInitializer init_;
  Vec3 bias_guess_ = Vec3::Zero();
  plv::init::StaticInitResult last_static_;
  bool have_static_ = false;
  std::int64_t last_static_t_ = 0;
  std::vector<std::unique_ptr<PendingFrame>> buffered_;
  std::string init_reason_;
  ReplayResult res_;
};

}  // namespace

bool known_variant(const std::string& name) {
  plv::sim::Variant v;
  return plv::sim::variant_from_name(name, v);
}

ReplayResult run_replay(const EurocSequence& seq, const ReplayOptions& opt,
                        const std::function<void(std::size_t, std::size_t, const plv::eval::Trajectory&)>& progress) {
  plv::sim::Variant v;
  if (!plv::sim::variant_from_name(opt.variant, v)) {
    ReplayResult r;
    r.message = "unknown variant '" + opt.variant + "' (known: " + plv::sim::known_variant_names() + ")";
    return r;
  }
  auto p = std::make_unique<Pipeline>(seq, opt, v);
  return p->run(progress);
}

}  // namespace plv::replay
