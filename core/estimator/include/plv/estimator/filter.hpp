#pragma once
// PLV-IEKF / MSCKF filter over a sliding window of N camera clones (paper section IV).
//
// - State: IMU (R_G_I, v_I_in_G, p_I_in_G, b_g, b_a) + N clone slots (R_G_C, p_C_in_G); error state
//   15 + 6N in the order [th, v, p, b_g, b_a, clone 0 (th, p), ..., clone N-1] (state.hpp, idx::).
// - Error form chosen per instance (FilterConfig::error_form): right-invariant or standard MSCKF; the
//   code path is otherwise identical.
// - Every buffer is a member with a compile-time size: nothing allocates after construction. The
//   object is large (the covariance alone is (15+6N)^2 doubles): create it with std::make_unique or
//   in static storage, never on a thread's stack.
// - Use: initialize() once, then add_imu() for every IMU sample and add_frame() for every camera frame,
//   in time order; zero_velocity_update() when a standstill detector says the platform is at rest.
//   add_frame() is the recipe of docs/estimator.md, "Frame processing order".
//
// This header is the interface. The per-frame members' bodies are in filter_impl.hpp, included only
// by the translation units that instantiate a filter: Filter<kRobotWindow> (robot_window.hpp), the robot's window, is
// compiled once, in core/estimator/src/filter_20.cpp (library plv::filter; extern below); a translation unit that uses
// another window size includes filter_impl.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "plv/estimator/chi2.hpp"
#include "plv/estimator/config.hpp"
#include "plv/estimator/imu.hpp"
#include "plv/estimator/imu_propagator.hpp"
#include "plv/estimator/linalg/buffer.hpp"
#include "plv/estimator/linalg/dense_kernels.hpp"
#include "plv/estimator/linalg/gemm.hpp"
#include "plv/estimator/line_tracks.hpp"
#include "plv/estimator/msckf_update.hpp"
#include "plv/estimator/point_tracks.hpp"
#include "plv/estimator/robot_window.hpp"
#include "plv/estimator/state.hpp"
#include "plv/estimator/stats.hpp"
#include "plv/estimator/zupt_update.hpp"

namespace plv {

// FilterStats counts rejections by reason in arrays of 8.
static_assert(static_cast<int>(TriangulationStatus::kRankDeficient) < 8, "FilterStats::tracks_geometry size");
static_assert(static_cast<int>(LineTriangulationStatus::kRankDeficient) < 8, "FilterStats::lines_geometry size");

/// The filter over a window of N clone slots, with room for MaxTracks point tracks and
/// MaxLineTracks line tracks (observations beyond them are counted drops, ObsReject::kStoreFull).
template <int N, int MaxTracks = 512, int MaxLineTracks = 128>
class Filter {
 public:
  static_assert(N >= 2 && N <= 64, "window size");
  static constexpr int kWindow = N;                               ///< clone slots
  static constexpr int kDim = idx::kImuDim + idx::kCloneDim * N;  ///< error-state dimension
  static constexpr int kCloneBlock = idx::kCloneDim * N;          ///< clone block of the error state
  /// IMU samples queued between frames; when full, the older half is propagated at once (add_imu).
  static constexpr int kImuBuffer = 1024;

  /// Configuration is fixed for the filter's life. The filter starts uninitialised.
  explicit Filter(const FilterConfig& cfg) : cfg_(cfg), update_(cfg) { reset(); }

  Filter(const Filter&) = delete;
  Filter& operator=(const Filter&) = delete;

  /// Start (or restart) from x0 (its t_ns is the state time) with IMU covariance P0 (15x15, error
  /// order [th, v, p, b_g, b_a] in this filter's error form). Clears the window, the tracks and the
  /// queued IMU samples; counters (stats(), zupt_stats()) keep counting.
  void initialize(const ImuState& x0, const Mat<15, 15>& P0) {
    reset();
    x_ = x0;
    cov().template topLeftCorner<15, 15>() = P0;
    initialized_ = true;
  }

  /// True after initialize(); before it, frames are rejected (FrameReject::kNotInitialized).
  bool initialized() const { return initialized_; }
  /// The configuration given to the constructor.
  const FilterConfig& config() const { return cfg_; }
  /// The IMU state at the state time imu().t_ns (the last frame or propagate_to() time).
  const ImuState& imu() const { return x_; }
  /// Every counter since construction (per-frame figures: add_frame()'s FrameReport).
  const FilterStats& stats() const { return stats_; }
  /// Clones in the window (0..N).
  int num_clones() const { return num_clones_; }

  /// Covariance of the IMU [th, p] error (6x6: rad, m) in this filter's error form.
  Mat6 pose_covariance() const {
    Mat6 C;
    const auto Pm = cov_view();
    C.template block<3, 3>(0, 0) = Pm.template block<3, 3>(idx::kTh, idx::kTh);
    C.template block<3, 3>(0, 3) = Pm.template block<3, 3>(idx::kTh, idx::kPos);
    C.template block<3, 3>(3, 0) = Pm.template block<3, 3>(idx::kPos, idx::kTh);
    C.template block<3, 3>(3, 3) = Pm.template block<3, 3>(idx::kPos, idx::kPos);
    return C;
  }

  /// Covariance of the IMU error (15x15, order [th, v, p, b_g, b_a]).
  Mat<15, 15> imu_covariance() const { return cov_view().template topLeftCorner<15, 15>(); }

  /// The full covariance (kDim x kDim; the propagated IMU-clone cross terms are brought up to date
  /// first). The view is valid until the next call that changes the filter.
  typename linalg::Buffer<kDim, kDim>::ConstMapT covariance() {
    flush_cross_covariance();
    return cov_view();
  }

  /// Clone in slot s, 0 <= s < N (meaningful only if slot_used(s)).
  const CameraClone& clone(int s) const { return clones_[s]; }
  /// Whether slot s (0 <= s < N) holds a clone of the window.
  bool slot_used(int s) const { return slot_used_[s]; }

  /// Queue one IMU sample (IMU frame, time of the plv clock). Rejected samples (non-finite, beyond
  /// the plausibility bounds of imu.hpp, not after the previous one, too old, or after a gap above
  /// FilterConfig::max_imu_gap_ns) are counted by reason (stats().imu_rejected) and ignored: returns
  /// false. Samples may arrive before initialize(); initialize() discards them, and past kImuBuffer of
  /// them the oldest is forgotten, counted as ImuReject::kBufferFull.
  bool add_imu(const ImuSample& s) {
    const ImuReject why = check_imu(s);
    if (why != ImuReject::kCount) {
      ++stats_.imu_rejected[static_cast<int>(why)];
      if (why == ImuReject::kGap) last_imu_t_ = s.t_ns;  // a gap is reported once, not forever
      return false;
    }
    if (imu_count_ == kImuBuffer) {
      if (initialized_) {
        // Bounded memory: propagate through the older half now.
        propagate_to(imu_buf_[(imu_head_ + kImuBuffer / 2) % kImuBuffer].t_ns);
      } else {
        // Before initialize() nothing consumes the queue (and initialize() discards it): the oldest
        // sample makes room, counted, so the ring never holds more than its capacity.
        imu_head_ = (imu_head_ + 1) % kImuBuffer;
        --imu_count_;
        ++stats_.imu_rejected[static_cast<int>(ImuReject::kBufferFull)];
      }
    }
    imu_buf_[(imu_head_ + imu_count_) % kImuBuffer] = s;
    ++imu_count_;
    last_imu_t_ = s.t_ns;
    have_imu_ = true;
    ++stats_.imu_accepted;
    return true;
  }

  /// Propagate state and covariance to time t (ns) with the queued IMU samples (interpolated at t;
  /// held past the newest sample, counted in stats().imu_extrapolations). No-op before initialize()
  /// or if t is not after the state time.
  void propagate_to(TimeNs t);

  /// Process one camera frame at time t (ns) with its point observations (undistorted, normalised
  /// image plane, one per track id; count may be 0 with obs == nullptr).
  FrameReport add_frame(TimeNs t, const PointObservation* obs, int count) {
    return add_frame(t, obs, count, nullptr, 0);
  }

  /// Process one camera frame with point and line observations (lines are used when
  /// config().use_lines; their VPs when config().use_vps). The frame time must be at or after the
  /// state time and after the newest clone, else the frame is rejected and counted. Returns what
  /// this frame did (derived from stats(): frame_report()).
  FrameReport add_frame(TimeNs t, const PointObservation* obs, int count, const LineObservation* lines, int line_count);

  /// Zero-velocity update (zupt_model.hpp, docs/estimator.md "Zero-velocity update") at the filter's
  /// state time: the caller's standstill detector says the platform is at rest. Call propagate_to(t)
  /// first to apply it at time t (add_frame(t, ...) may follow). Gated with the chi-square test at
  /// config().chi2_probability; every outcome is counted (zupt_stats()).
  ZuptResult zero_velocity_update(const ZuptMeasurement& z);

  /// Outcomes of zero_velocity_update() since construction.
  const ZuptStats& zupt_stats() const { return zupt_stats_; }

 private:
  using PMap = typename linalg::Buffer<kDim, kDim>::MapT;
  using ConstPMap = typename linalg::Buffer<kDim, kDim>::ConstMapT;
  using Update = MsckfUpdate<N, kDim>;

  /// The covariance P (kDim x kDim), writable and read-only.
  PMap cov() { return p_.m(); }
  ConstPMap cov_view() const { return p_.m(); }

  void reset() {
    x_ = ImuState{};
    cov().setZero();
    phi_acc_.setIdentity();
    cross_dirty_ = false;
    slot_used_.fill(false);
    slot_seq_.fill(0);
    num_clones_ = 0;
    seq_ = 0;
    newest_clone_t_ = 0;
    imu_head_ = 0;
    imu_count_ = 0;
    have_prev_ = false;
    have_imu_ = false;
    last_imu_t_ = 0;
    tracks_.clear();
    line_tracks_.clear();
    initialized_ = false;
  }

  ImuReject check_imu(const ImuSample& s) const {
    if (!s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite()) return ImuReject::kNonFinite;
    if (s.gyro_rad_s.cwiseAbs().maxCoeff() > kImuMaxPlausibleGyro_rad_s ||
        s.accel_m_s2.cwiseAbs().maxCoeff() > kImuMaxPlausibleAccel_m_s2) {
      return ImuReject::kOutOfRange;
    }
    if (have_imu_ && s.t_ns <= last_imu_t_) return ImuReject::kNonMonotonic;
    if (initialized_ && s.t_ns < x_.t_ns - cfg_.max_imu_gap_ns) return ImuReject::kNonMonotonic;
    if (have_imu_ && s.t_ns - last_imu_t_ > cfg_.max_imu_gap_ns) return ImuReject::kGap;
    return ImuReject::kCount;
  }

  // ---- The per-frame path (bodies in filter_impl.hpp).

  /// One IMU interval [a.t, b.t] with the averaged samples.
  void step(const ImuSample& a, const ImuSample& b);

  /// P_IC <- Phi_acc P_IC for the IMU steps since the last flush: one O(N) product per frame
  /// instead of one per IMU step.
  void flush_cross_covariance();

  /// Observations of one kind into their track store; invalid ones, a full store and a second
  /// observation of a track in the same frame are counted drops (FilterStats::obs_rejected).
  template <typename Store, typename Obs>
  void ingest(Store& store, const Obs* obs, int count);

  /// Slot of the oldest clone, -1 if the window is empty.
  int oldest_slot() const;

  /// Tracks that ended (no observation in this frame), and, when the window is full, tracks that
  /// touch the clone about to be marginalised (oldest_bit). Both are used once and then removed.
  /// Returns how many were written to `selected`; tracks too short are counted in stat_short.
  template <typename Store, std::size_t Cap>
  int select_tracks(Store& store, std::array<int, Cap>& selected, std::uint64_t oldest_bit, std::uint64_t& stat_short);

  /// After a track was used: one with an observation in this frame goes on as a new track.
  template <typename Store>
  static void retire(Store& store, int t);

  /// The MSCKF update with the selected tracks (docs/estimator.md "Update", steps 1-7).
  void run_update();

  void retract(const Vec<kDim>& dx);

  void marginalize_oldest();

  /// Clone the camera pose at the current IMU state into a free slot (paper: clone augmentation).
  void augment(TimeNs t);

  /// The frame's queued observations become the new clone's (slot new_slot_).
  void attach_pending();
  template <typename Store>
  void attach_pending(Store& store);

  FilterConfig cfg_;
  ImuState x_;
  bool initialized_ = false;

  linalg::Buffer<kDim, kDim> p_;  ///< covariance P (IMU-clone cross terms stale while cross_dirty_)
  /// phi_acc_: product of the IMU transition matrices since the last flush_cross_covariance();
  /// phi_, qd_: one step's transition and noise; tmp15_: product scratch.
  Mat<15, 15> phi_acc_, phi_, qd_, tmp15_;
  Mat<15, kCloneBlock> cross_;  ///< scratch: Phi_acc P_IC
  Mat<6, kDim> aug_rows_;       ///< the new clone's covariance rows J P_I,:
  Vec<kDim> dx_;                ///< error-state correction of an update
  bool cross_dirty_ = false;

  std::array<CameraClone, N> clones_;
  std::array<bool, N> slot_used_;
  std::array<std::uint64_t, N> slot_seq_;  ///< age of each slot's clone (larger: newer)
  int num_clones_ = 0;
  int new_slot_ = 0;  ///< slot of the newest clone
  std::uint64_t seq_ = 0;
  TimeNs newest_clone_t_ = 0;

  std::array<ImuSample, kImuBuffer> imu_buf_;  ///< ring of queued samples (imu_head_, imu_count_)
  int imu_head_ = 0;
  int imu_count_ = 0;
  ImuSample prev_sample_;  ///< the sample at or before the state time (start of the next interval)
  bool have_prev_ = false;
  bool have_imu_ = false;
  TimeNs last_imu_t_ = 0;

  PointTrackStore<N, MaxTracks> tracks_;
  std::array<int, MaxTracks> selected_;  ///< the frame's point tracks for the update
  int num_selected_ = 0;
  LineTrackStore<N, MaxLineTracks> line_tracks_;
  std::array<int, MaxLineTracks> selected_lines_;  ///< the frame's line tracks for the update
  int num_selected_lines_ = 0;

  linalg::GemmWorkspace ws_;
  Update update_;
  FilterStats stats_;
  ZuptUpdate<kDim> zupt_{cfg_.chi2_probability};  // after cfg_ (declaration order)
  ZuptStats zupt_stats_;
};

extern template class Filter<kRobotWindow>;

}  // namespace plv
