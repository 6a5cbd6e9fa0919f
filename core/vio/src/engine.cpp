#include "plv/vio/engine.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>

#include "initialization.hpp"
#include "plv/estimator/filter.hpp"
#include "plv/estimator/imu_propagator.hpp"
#include "plv/estimator/so3.hpp"
#include "plv/frontend/estimator_adapter.hpp"
#include "plv/frontend/frontend.hpp"
#include "plv/init/standstill.hpp"
#include "plv/init/static_init.hpp"
#include "plv/vio/variant.hpp"
#include "plv/vio/vio_config.hpp"
#include "recovery.hpp"

namespace plv::vio {
namespace {

using plv::frontend::FramePacket;
using plv::frontend::to_estimator;
using SteadyClock = std::chrono::steady_clock;
using FilterT = plv::Filter<kRobotWindow>;

double ms_since(SteadyClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
}

/// A fixed-capacity FIFO of estimator IMU samples; when full the oldest is forgotten (counted).
template <int Capacity>
class SampleFifo {
 public:
  void push(const plv::ImuSample& s) {
    if (size_ == Capacity) {
      pop_front();
      ++forgotten_;
    }
    buf_[(head_ + size_) % Capacity] = s;
    ++size_;
  }
  void pop_front() {
    head_ = (head_ + 1) % Capacity;
    --size_;
  }
  int size() const { return size_; }
  const plv::ImuSample& at(int i) const { return buf_[(head_ + i) % Capacity]; }
  std::uint64_t forgotten() const { return forgotten_; }

 private:
  std::array<plv::ImuSample, Capacity> buf_{};
  int head_ = 0, size_ = 0;
  std::uint64_t forgotten_ = 0;
};

/// Median pixel motion of the point tracks of `cur` that were in `prev`; NaN if none (no evidence of a
/// standstill: the standstill tests count it as motion).
double median_disparity_px(const plv::frontend::PointFeature* prev, int num_prev, const FramePacket& cur) {
  std::array<double, plv::frontend::kMaxPoints> d{};
  int n = 0;
  for (int i = 0; i < cur.num_points; ++i) {
    for (int j = 0; j < num_prev; ++j) {
      if (prev[j].track_id == cur.points[i].track_id) {
        d[n++] = static_cast<double>((cur.points[i].px - prev[j].px).norm());
        break;
      }
    }
  }
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(d.begin(), d.begin() + n / 2, d.begin() + n);
  return d[n / 2];
}

/// One frame's observations on their way to the filter (buffered until initialization).
struct PendingFrame {
  std::int64_t t_ns = 0;
  int num_points = 0, num_lines = 0;
  std::array<PointObservation, plv::frontend::kMaxPoints> points;
  std::array<LineObservation, plv::frontend::kMaxLines> lines;
};

class Engine final : public VioEngine {
 public:
  Engine(const Calibration& calib, const Variant& v, const EngineOptions& opt)
      : calib_(calib),
        init_mode_(opt.init),
        pose_verdict_(opt.pose_verdict),
        ground_truth_(opt.ground_truth.state_at),
        // The gyro bias the front end's rotation prior uses, fixed at construction (see engine.hpp).
        fe_bias_(opt.init == InitMethod::kGroundTruth ? opt.ground_truth.frontend_gyro_bias : Vec3::Zero()),
        fe_(std::make_unique<plv::frontend::Frontend>(calib.cam, frontend_config(v))),
        fe_imu_(std::make_unique<SampleFifo<kFifo>>()),
        fe_health_(std::make_unique<FrontendHealth>(calib.cam)),
        filter_(std::make_unique<FilterT>(filter_config(calib, v))),
        since_(std::make_unique<SampleFifo<kFifo>>()),
        cur_(std::make_unique<PendingFrame>()),
        prev_points_(std::make_unique<std::array<plv::frontend::PointFeature, plv::frontend::kMaxPoints>>()),
        init_(std::make_unique<plv::init::StaticInitializer>()),
        pre_init_imu_(std::make_unique<SampleFifo<kFifo>>()),
        still_(std::make_unique<plv::init::StandstillDetector>(zupt_standstill_config())),
        health_(std::make_unique<EstimatorHealth>(opt.health, opt.max_frames)) {
    if (opt.init == InitMethod::kDynamic || opt.init == InitMethod::kAuto) {
      dyn_ = std::make_unique<DynamicStart>(filter_->config());
    }
    traj_.reserve(opt.max_frames);
    fe_times_.reserve(opt.max_frames);
    be_times_.reserve(opt.max_frames);
  }

  // ---- front-end half ----
  void frontend_imu(const plv::platform::ImuSample& s) override { fe_imu_->push(to_estimator(s)); }

  void frontend_frame(const plv::platform::ImageMeta& meta, const std::uint8_t* pixels, FramePacket* out) override {
    fe_health_->note_imu_forgotten(fe_imu_->forgotten(), meta.t_ns);
    plv::frontend::ImageFlags flags;
    if (!fe_health_->check_frame(meta.t_ns, pixels, meta.width, meta.height, meta.stride, &flags)) {
      // Refused before OpenCV: an empty packet; the gyro prior keeps spanning from the last processed frame.
      out->clear(meta.t_ns);
      out->image = flags;
      return;
    }
    Eigen::Matrix3d R_cur_prev;
    const bool have_prior = gyro_prior(meta.t_ns, &R_cur_prev);
    // The front end only reads the image (cv::Mat wants a non-const pointer).
    const cv::Mat gray(static_cast<int>(meta.height), static_cast<int>(meta.width), CV_8UC1,
                       const_cast<std::uint8_t*>(pixels),
                       meta.stride);  // NOLINT(cppcoreguidelines-pro-type-const-cast)
    fe_->process(meta.t_ns, gray, have_prior ? &R_cur_prev : nullptr, out);
    out->image = flags;
    const plv::frontend::StageTimes& ft = fe_->times();
    if (fe_times_.size() < fe_times_.capacity()) {
      fe_times_.push_back(FrontendTime{meta.t_ns, ft.points_ms, ft.lines_ms, ft.vps_ms, ft.total_ms});
    }
    fe_prev_t_ = meta.t_ns;
  }

  // ---- estimator half ----
  void estimator_imu(const plv::platform::ImuSample& raw) override {
    const plv::ImuSample s = to_estimator(raw);
    still_->add_imu(s);
    if (running()) {
      filter_->add_imu(s);
      since_->push(s);
    } else {
      init_->add_imu(s);
      if (dyn_) dyn_->add_imu(s);
      pre_init_imu_->push(s);
    }
  }

  void estimator_frame(const FramePacket& pkt) override {
    const auto t0 = SteadyClock::now();
    if (counters_.t_first_frame_ns == 0) counters_.t_first_frame_ns = pkt.t_ns;
    PendingFrame& f = *cur_;
    f.t_ns = pkt.t_ns;
    f.num_points = plv::frontend::to_point_observations(pkt, f.points.data(), plv::frontend::kMaxPoints);
    f.num_lines = plv::frontend::to_line_observations(pkt, f.lines.data(), plv::frontend::kMaxLines);
    // A refused or frozen image has no information about motion: its observations are not used and its
    // disparity counts as motion (no standstill is detected from a frozen camera).
    const bool vision_ok = pkt.image.usable && !pkt.image.frozen;
    if (!pkt.image.usable) ++counters_.frames_unusable;
    if (pkt.image.frozen) ++counters_.frames_frozen;
    const double disparity = have_prev_ && vision_ok ? median_disparity_px(prev_points_->data(), num_prev_points_, pkt)
                                                     : std::numeric_limits<double>::quiet_NaN();
    if (pkt.image.usable) {
      std::copy(pkt.points.begin(), pkt.points.begin() + pkt.num_points, prev_points_->begin());
      num_prev_points_ = pkt.num_points;
      have_prev_ = true;
    }
    still_->add_frame(pkt.t_ns, disparity);
    if (running()) {
      if (vision_ok) {
        add_frame(f);
      } else {
        propagate_frame(f.t_ns, pkt.image);
      }
      judge_pose(f.t_ns);
    } else if (vision_ok) {
      try_initialize(f, disparity);
    } else {
      ++counters_.frames_before_init;
    }
    if (running()) {
      trim_since();
      started_ = true;
      health_->note_imu_forgotten("estimator IMU buffer", since_->forgotten(), &since_seen_, pkt.t_ns);
    } else {
      trim_pre_init(pkt.t_ns);
    }
    if (be_times_.size() < be_times_.capacity()) be_times_.push_back(BackendTime{pkt.t_ns, ms_since(t0)});
  }

  bool predict(const plv::platform::ImuSample* newer, std::size_t n, plv::platform::PoseStamped* out) override {
    if (!running()) return false;
    // Mean-only propagation from the filter's state through the samples it holds but has not used
    // (since_) and then the ones it has not been given (newer); averaged consecutive samples as in
    // Filter::step. The filter is not touched.
    ImuState x = filter_->imu();
    const Vec3& g = filter_->config().gravity_in_G;
    bool have_prev = false;
    plv::ImuSample prev;
    auto step = [&](const plv::ImuSample& s) {
      if (s.t_ns <= x.t_ns) {
        prev = s;
        have_prev = true;
        return;
      }
      const Vec3 w = (have_prev ? 0.5 * (prev.gyro_rad_s + s.gyro_rad_s) : s.gyro_rad_s) - x.b_g;
      const Vec3 a = (have_prev ? 0.5 * (prev.accel_m_s2 + s.accel_m_s2) : s.accel_m_s2) - x.b_a;
      Mat3 R;
      Vec3 v, p;
      integrate_mean(x, w, a, g, ns_to_s(s.t_ns - x.t_ns), R, v, p);
      x.R_G_I = R;
      x.v_I_in_G = v;
      x.p_I_in_G = p;
      x.t_ns = s.t_ns;
      prev = s;
      have_prev = true;
    };
    for (int i = 0; i < since_->size(); ++i) step(since_->at(i));
    for (std::size_t i = 0; i < n; ++i) step(to_estimator(newer[i]));
    write_pose(x.t_ns, x.R_G_I, x.p_I_in_G, out);
    // The health of the newest frame's estimate (plv::platform::PoseStamped::health's codes).
    const plv::health::HealthStatus& h = health_->status();
    out->health = static_cast<std::uint8_t>(h.state);
    out->health_reason = static_cast<std::uint8_t>(h.reason);
    out->health_reasons = h.reasons;
    return true;
  }

  // ---- results ----
  const plv::eval::Trajectory& trajectory() const override { return traj_; }
  const std::vector<FrontendTime>& frontend_times() const override { return fe_times_; }
  const std::vector<BackendTime>& backend_times() const override { return be_times_; }
  bool started() const override { return started_; }
  const std::vector<PoseHealth>& pose_health() const override { return health_->poses(); }
  plv::health::HealthState health_state() const override { return health_->state(); }
  plv::health::HealthSummary health_summary() const override { return health_->summary(); }
  void merge_findings(plv::health::Registry* into) const override {
    into->merge(fe_health_->registry());
    into->merge(health_->registry());
  }

  EngineCounters counters() const override {
    EngineCounters c = counters_;
    c.init = init_mode_;
    c.init_attempts = init_counts_.attempts();
    c.init_refusals = init_counts_.refusals();
    c.reinitializing = reinitializing_;
    c.filter = filter_->stats();
    c.zupt = filter_->zupt_stats();
    c.filter_started = filter_->initialized();
    c.init_reason = init_reason_;
    c.imu_pre_init_discarded = pre_init_discarded_ + pre_init_imu_->forgotten();
    return c;
  }

 private:
  static constexpr int kFifo = 2048;  // > 10 s of 200 Hz IMU between two frames
  /// ZUPT velocity sigma: at rest the true velocity is rotor vibration, a few mm/s.
  static constexpr double kZuptSigmaVelocity = 0.01;

  /// The standstill test for zero-velocity updates: the initializer's (one definition of standstill).
  static plv::init::StandstillConfig zupt_standstill_config() { return plv::init::StaticInitConfig{}.standstill; }

  static void write_pose(std::int64_t t, const Mat3& R, const Vec3& p, plv::platform::PoseStamped* out) {
    const Eigen::Quaterniond q(R);
    out->t_ns = t;
    out->p_I_in_G = {p.x(), p.y(), p.z()};
    out->q_G_I_xyzw = {q.x(), q.y(), q.z(), q.w()};
  }

  /// R_Ck_Ck-1 from the gyro samples since the previous frame (rate of sample i held over
  /// (t_{i-1}, t_i]), with the bias fixed at construction. Samples up to t are then forgotten.
  bool gyro_prior(std::int64_t t, Eigen::Matrix3d* R_cur_prev) {
    Mat3 R = Mat3::Identity();  // R_Iprev_Icur
    bool any = false;
    if (fe_prev_t_ != 0) {
      std::int64_t tk = fe_prev_t_;
      for (int i = 0; i < fe_imu_->size() && tk < t; ++i) {
        const plv::ImuSample& s = fe_imu_->at(i);
        const std::int64_t te = std::min(s.t_ns, t);
        if (te <= tk) continue;
        R = R * so3::Exp((s.gyro_rad_s - fe_bias_) * ns_to_s(te - tk));
        tk = te;
        any = true;
      }
    }
    while (fe_imu_->size() > 0 && fe_imu_->at(0).t_ns <= t) fe_imu_->pop_front();
    if (!any) return false;
    *R_cur_prev = calib_.cam.R_I_C.transpose() * R.transpose() * calib_.cam.R_I_C;
    return true;
  }

  /// Keeps the newest sample at or before the filter's time and the later ones (predict's input).
  void trim_since() {
    const std::int64_t t = filter_->imu().t_ns;
    while (since_->size() > 1 && since_->at(1).t_ns <= t) since_->pop_front();
  }

  /// A zero-velocity update at t when the standstill detector says the platform is at rest
  /// (docs/replay.md, "Zero-velocity update"): velocity rows, and gyro rows with the mean reading over
  /// the samples since the previous frame given to the filter (independent of the previous update's).
  bool zero_velocity_update(std::int64_t t) {
    const plv::init::StandstillResult st = still_->test(t);
    if (st.status != plv::init::StandstillStatus::kStill) return false;
    ++counters_.zupt_still_frames;
    filter_->propagate_to(t);
    ZuptMeasurement z;
    z.sigma_velocity_m_s = kZuptSigmaVelocity;
    Vec3 sw = Vec3::Zero(), sww = Vec3::Zero();
    int n = 0;
    for (int i = 0; i < since_->size(); ++i) {
      const plv::ImuSample& s = since_->at(i);
      if (s.t_ns <= last_filter_frame_t_ || s.t_ns > t) continue;
      sw += s.gyro_rad_s;
      sww += s.gyro_rad_s.cwiseProduct(s.gyro_rad_s);
      ++n;
    }
    if (last_filter_frame_t_ > 0 && n >= 2) {
      z.use_gyro = true;
      z.gyro_mean_rad_s = sw / n;
      const Vec3 var = (sww / n - z.gyro_mean_rad_s.cwiseProduct(z.gyro_mean_rad_s)).cwiseMax(0.0);
      // The mean's sigma: white noise over the interval, or the samples' own spread (vibration) if larger.
      const double white =
          filter_->config().imu_noise.gyro_noise_density / std::sqrt(ns_to_s(t - last_filter_frame_t_));
      z.sigma_gyro_rad_s = std::max(white, std::sqrt(var.maxCoeff() / n));
    }
    return filter_->zero_velocity_update(z).status == ZuptStatus::kApplied;
  }

  void add_frame(const PendingFrame& f) {
    FrameFacts facts;
    facts.zupt_applied = zero_velocity_update(f.t_ns);
    const FrameReport rep = filter_->add_frame(f.t_ns, f.points.data(), f.num_points, f.lines.data(), f.num_lines);
    last_filter_frame_t_ = f.t_ns;
    filter_pose(f.t_ns, rep, facts);
  }

  /// A frame whose image is not usable or frozen: the filter only propagates to it (IMU only).
  void propagate_frame(std::int64_t t, const plv::frontend::ImageFlags& img) {
    filter_->propagate_to(t);
    FrameFacts facts;
    facts.imu_only = true;
    facts.camera_frozen = img.frozen;
    filter_pose(t, FrameReport{}, facts);
  }

  /// Records the filter's pose at t and its health state.
  void filter_pose(std::int64_t t, const FrameReport& rep, FrameFacts facts) {
    const ImuState& x = filter_->imu();
    const std::uint64_t gaps = filter_->stats().imu_rejected[static_cast<int>(ImuReject::kGap)];
    facts.gap_bridged = gaps > gaps_seen_;
    gaps_seen_ = gaps;
    facts.tracks_contradicting = contradicting_tracks(filter_->stats(), &geometry_seen_, &line_geometry_seen_);
    plv::eval::StampedPose p;
    p.t_ns = t;
    p.R_W_I = x.R_G_I;
    p.p_I_in_W = x.p_I_in_G;
    health_->on_filter_pose(frame_health_input(t, rep, facts, x, filter_->imu_covariance()), record(p));
  }

  /// Keeps the pose (true) unless max_frames are recorded already (counted: never a reallocation).
  bool record(const plv::eval::StampedPose& p) {
    if (traj_.size() < traj_.capacity()) {
      traj_.push_back(p);
      return true;
    }
    ++counters_.poses_not_recorded;
    return false;
  }

  /// Before initialization: the start needs the newest sample at or before the start frame (no earlier
  /// than this one) and every later one; older samples are discarded. Samples the buffer forgot after
  /// the first frame are a finding (more than kFifo samples between two frames).
  void trim_pre_init(std::int64_t t) {
    while (pre_init_imu_->size() > 1 && pre_init_imu_->at(1).t_ns <= t) {
      pre_init_imu_->pop_front();
      ++pre_init_discarded_;
    }
    if (!pre_init_frame_seen_) {
      pre_init_frame_seen_ = true;
      pre_init_seen_ = pre_init_imu_->forgotten();
    }
    health_->note_imu_forgotten("pre-initialization IMU buffer", pre_init_imu_->forgotten(), &pre_init_seen_, t);
  }

  void hold_pose(std::int64_t t, const Mat3& R) {
    plv::eval::StampedPose p;
    p.t_ns = t;
    p.R_W_I = R;
    if (record(p)) health_->on_held_pose(t);
    ++counters_.frames_static_hold;
  }

  /// Starts the filter when possible (ground truth at this frame, or the platform moving after a
  /// detected standstill); otherwise buffers the frame (start-up: may allocate).
  void try_initialize(const PendingFrame& frame, double disparity) {
    if (init_mode_ == InitMethod::kGroundTruth) {
      ImuState x0;
      if (!ground_truth_(frame.t_ns, &x0)) {
        init_counts_.attempt();
        init_counts_.refusal("frame outside the ground truth");
        ++counters_.frames_before_init;
        init_reason_ = "frame outside the ground truth";
        return;
      }
      x0.t_ns = frame.t_ns;
      init_counts_.attempt();
      counters_.init_started_by = InitMethod::kGroundTruth;
      // Ground truth is good but not perfect: the estimated biases and the Vicon-camera time alignment.
      start_filter(x0, plv::init::groundtruth_prior(0.01, 0.05, 1e-3, 0.005, 0.05));
      add_frame(frame);
      return;
    }
    if (init_mode_ == InitMethod::kDynamic) {
      try_dynamic(frame);
      return;
    }
    init_->add_frame(frame.t_ns, disparity);
    buffered_.push_back(std::make_unique<PendingFrame>(frame));
    const std::int64_t t_now = frame.t_ns;
    const plv::init::StaticInitResult r = init_->try_initialize(t_now);
    if (r.status != plv::init::StaticInitStatus::kNotEnoughData) {
      init_counts_.attempt();
      if (r.status != plv::init::StaticInitStatus::kOk) init_counts_.refusal(plv::init::to_string(r.status));
    }
    if (r.status == plv::init::StaticInitStatus::kOk) {
      if (!reinitializing_) counters_.init_started_by = InitMethod::kStatic;
      // At rest (IMU and images): the window's frames before t_now are output at the static estimate
      // (zero velocity, position at the origin, attitude and gyro bias from the window); the filter starts
      // from it at t_now and runs on, with zero-velocity updates while the standstill lasts.
      if (reinitializing_) {
        counters_.frames_before_init += buffered_.size() - 1;  // a re-start: not held at p = 0 (a gap)
      } else {
        for (std::size_t i = 0; i + 1 < buffered_.size(); ++i) hold_pose(buffered_[i]->t_ns, r.x0.R_G_I);
      }
      start_filter(r.x0, r.P0);
      add_frame(*buffered_.back());
      buffered_.clear();
      return;
    }
    // Frames older than the window can no longer be part of the standstill: they are dropped.
    const std::int64_t t_window = t_now - s_to_ns(plv::init::StaticInitConfig{}.standstill.window_s);
    while (buffered_.size() > 1 && buffered_.front()->t_ns < t_window) {
      buffered_.erase(buffered_.begin());
      ++counters_.frames_before_init;
    }
    init_reason_ = plv::init::to_string(r.status);
    // Auto: the standstill test failed (moving, or gravity off at rest): the dynamic initializer tries.
    // While the standstill window is not covered yet neither can decide (static has the shorter window).
    if (init_mode_ == InitMethod::kAuto && r.status != plv::init::StaticInitStatus::kNotEnoughData) {
      if (try_dynamic(frame)) {
        counters_.frames_before_init += buffered_.size() - 1;  // the static window's frames: not output
        buffered_.clear();
      }
    } else if (init_mode_ == InitMethod::kAuto) {
      dyn_->add_frame(frame.t_ns, frame.points.data(), frame.num_points);
    }
  }

  /// Feeds the frame to the dynamic initializer and tries a start at it; on success the filter starts at
  /// this frame (the window's earlier frames are not output). Otherwise the frame is not given to the filter.
  bool try_dynamic(const PendingFrame& frame) {
    dyn_->add_frame(frame.t_ns, frame.points.data(), frame.num_points);
    plv::init::DynamicInitResult& r = *dyn_result_;
    if (!dyn_->try_start(frame.t_ns, &init_counts_, &r)) {
      if (init_mode_ == InitMethod::kDynamic) {
        ++counters_.frames_before_init;
        init_reason_ = plv::init::to_string(r.status);
      }
      return false;
    }
    DynamicStartInfo& d = counters_.dynamic_start;  // the first start's (a recovery's start is not kept)
    if (!reinitializing_) {
      d.valid = true;
      d.t_ns = frame.t_ns;
      d.t_first_ns = r.t_first_ns;
      d.R_G_I = r.x0.R_G_I;
      d.v_I_in_G = r.x0.v_I_in_G;
      d.p_I_first_in_G = r.p_I_first_in_G;
      d.sigma_tilt_rad = r.diag.sigma_tilt_rad;
      d.sigma_velocity_m_s = r.diag.sigma_velocity_m_s;
      d.scale_linear = r.diag.scale;
      d.tracks = r.diag.tracks;
    }
    if (!reinitializing_) counters_.init_started_by = InitMethod::kDynamic;
    ImuState x0 = r.x0;
    x0.t_ns = frame.t_ns;
    start_filter(x0, r.P0);
    add_frame(frame);
    return true;
  }

  /// The filter runs: started and not reset since (a reset waits for the re-initialization).
  bool running() const { return filter_->initialized() && !reinitializing_; }

  /// The caller's verdict on the pose just output: kOk marks it as the anchor of a later recovery, kLost
  /// resets the filter; the initializers then run again on the following frames (docs/init.md, "Recovery").
  /// Without a caller's verdict, kAuto and kDynamic runs judge by the engine's own health monitor (lost:
  /// reset and re-initialize; docs/health.md, docs/init.md "Recovery"); kStatic and kGroundTruth never
  /// reset (a static re-start needs a standstill, a ground-truth one is evaluation only).
  void judge_pose(std::int64_t t) {
    PoseVerdict v = PoseVerdict::kOk;
    if (pose_verdict_) {
      v = pose_verdict_(t, filter_->imu());
    } else if (init_mode_ == InitMethod::kAuto || init_mode_ == InitMethod::kDynamic) {
      const plv::health::HealthState h = health_->state();
      v = h == plv::health::HealthState::kLost
              ? PoseVerdict::kLost
              : (h == plv::health::HealthState::kOk ? PoseVerdict::kOk : PoseVerdict::kDegraded);
    } else {
      return;
    }
    if (v == PoseVerdict::kOk) {
      anchor_R_ = filter_->imu().R_G_I;
      anchor_p_ = filter_->imu().p_I_in_G;
      have_anchor_ = true;
    } else if (v == PoseVerdict::kLost) {
      ++counters_.resets;
      t_reset_ns_ = t;
      reinitializing_ = true;
      // The filter keeps its old state until initialize() replaces it; running() is false meanwhile.
      while (since_->size() > 0) since_->pop_front();
      while (pre_init_imu_->size() > 0) pre_init_imu_->pop_front();
      buffered_.clear();
      if (dyn_) dyn_->reset();
      last_filter_frame_t_ = 0;
      init_reason_ = "re-initializing after a reset (lost)";
    }
  }

  void start_filter(ImuState x0, Mat<15, 15> P0) {
    if (reinitializing_) {
      // Position and yaw from the last ok pose (a ground-truth start is already in the true frame).
      if (have_anchor_ && init_mode_ != InitMethod::kGroundTruth) {
        carry_over(anchor_R_, anchor_p_, filter_->config().error_form, &x0, &P0);
      }
      counters_.reinit_s += ns_to_s(x0.t_ns - t_reset_ns_);
      ++counters_.recoveries;
      reinitializing_ = false;
      health_->reset();  // lost is latched until the filter is re-initialized (the summary's times stay)
    } else {
      counters_.t_init_ns = x0.t_ns;
    }
    filter_->initialize(x0, P0);
    // The newest sample at or before t0 (propagation's left end), then every later one.
    const SampleFifo<kFifo>& pre = *pre_init_imu_;
    int first = 0;
    for (int i = 0; i < pre.size(); ++i) {
      if (pre.at(i).t_ns <= x0.t_ns) first = i;
    }
    for (int i = first; i < pre.size(); ++i) {
      filter_->add_imu(pre.at(i));
      since_->push(pre.at(i));
    }
    pre_init_discarded_ += static_cast<std::uint64_t>(first);
    while (pre_init_imu_->size() > 0) pre_init_imu_->pop_front();
    init_reason_.clear();
  }

  const Calibration calib_;
  InitMethod init_mode_;
  std::function<PoseVerdict(std::int64_t, const ImuState&)> pose_verdict_;  ///< health of output poses
  std::function<bool(std::int64_t, ImuState*)> ground_truth_;               ///< kGroundTruth: the state at a frame
  // Front-end half (front-end thread only).
  Vec3 fe_bias_;
  std::unique_ptr<plv::frontend::Frontend> fe_;
  std::unique_ptr<SampleFifo<kFifo>> fe_imu_;
  std::unique_ptr<FrontendHealth> fe_health_;  ///< image checks, front-end findings
  std::int64_t fe_prev_t_ = 0;
  std::vector<FrontendTime> fe_times_;
  // Estimator half (estimator thread only).
  std::unique_ptr<FilterT> filter_;
  std::unique_ptr<SampleFifo<kFifo>> since_;  ///< samples given to the filter since its state time
  std::unique_ptr<PendingFrame> cur_;
  std::unique_ptr<std::array<plv::frontend::PointFeature, plv::frontend::kMaxPoints>> prev_points_;
  int num_prev_points_ = 0;
  bool have_prev_ = false;
  std::unique_ptr<plv::init::StaticInitializer> init_;
  std::unique_ptr<SampleFifo<kFifo>> pre_init_imu_;  ///< samples before the start (trimmed per frame)
  std::uint64_t pre_init_discarded_ = 0;
  std::uint64_t pre_init_seen_ = 0;
  bool pre_init_frame_seen_ = false;
  std::vector<std::unique_ptr<PendingFrame>> buffered_;
  std::unique_ptr<plv::init::StandstillDetector> still_;  ///< drives the zero-velocity updates
  std::unique_ptr<DynamicStart> dyn_;                     ///< kDynamic / kAuto only
  std::unique_ptr<plv::init::DynamicInitResult> dyn_result_ = std::make_unique<plv::init::DynamicInitResult>();
  InitCounts init_counts_;
  bool reinitializing_ = false, have_anchor_ = false;
  std::int64_t t_reset_ns_ = 0;
  Mat3 anchor_R_ = Mat3::Identity();
  Vec3 anchor_p_ = Vec3::Zero();
  std::int64_t last_filter_frame_t_ = 0;
  std::unique_ptr<EstimatorHealth> health_;  ///< health monitor, per-pose states, estimator findings
  std::uint64_t since_seen_ = 0;             ///< since_->forgotten() already reported
  std::uint64_t gaps_seen_ = 0;              ///< the filter's IMU gap rejections at the last pose
  std::array<std::uint64_t, 8> geometry_seen_{}, line_geometry_seen_{};  ///< geometry rejections at the last pose
  std::string init_reason_;
  EngineCounters counters_;
  plv::eval::Trajectory traj_;
  std::vector<BackendTime> be_times_;
  bool started_ = false;
};

}  // namespace

std::unique_ptr<VioEngine> make_vio_engine(const Calibration& calib, const EngineOptions& opt) {
  Variant v;
  if (!variant_from_name(opt.variant, v)) return nullptr;
  if (opt.init == InitMethod::kGroundTruth && !opt.ground_truth.state_at) return nullptr;
  return std::make_unique<Engine>(calib, v, opt);
}

}  // namespace plv::vio
