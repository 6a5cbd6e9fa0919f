#pragma once
// PLV-IEKF / MSCKF filter over a sliding window of N camera clones (paper section IV).
//
// - State: IMU (R_G_I, v, p, b_g, b_a) + N clone slots (R_G_C, p_C_in_G); error state 15 + 6N.
// - Error form chosen per instance (ErrorForm): right-invariant or standard MSCKF; the code path is
//   otherwise identical.
// - Every buffer is a member with a compile-time size: nothing allocates after construction. The
//   object is large (the covariance alone is (15+6N)^2 doubles): create it with std::make_unique or
//   in static storage, never on a thread's stack.
// - Frame processing: propagate to the frame time, update with the tracks that ended (and, when the
//   window is full, the tracks that touch the oldest clone), marginalise the oldest clone, clone the
//   new camera pose. See docs/estimator.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "plv/estimator/chi2.hpp"
#include "plv/estimator/config.hpp"
#include "plv/estimator/imu_propagator.hpp"
#include "plv/estimator/linalg/buffer.hpp"
#include "plv/estimator/linalg/dense_kernels.hpp"
#include "plv/estimator/linalg/gemm.hpp"
#include "plv/estimator/line_tracks.hpp"
#include "plv/estimator/msckf_update.hpp"
#include "plv/estimator/point_tracks.hpp"
#include "plv/estimator/robot_window.hpp"
#include "plv/estimator/stats.hpp"
#include "plv/estimator/zupt_update.hpp"

namespace plv {

// FilterStats counts rejections by reason in arrays of 8.
static_assert(static_cast<int>(TriangulationStatus::kRankDeficient) < 8, "FilterStats::tracks_geometry size");
static_assert(static_cast<int>(LineTriangulationStatus::kRankDeficient) < 8, "FilterStats::lines_geometry size");

template <int N, int MaxTracks = 512, int MaxLineTracks = 128>
class Filter {
 public:
  static_assert(N >= 2 && N <= 64, "window size");
  static constexpr int kWindow = N;
  static constexpr int kDim = idx::kImuDim + idx::kCloneDim * N;
  static constexpr int kCloneBlock = idx::kCloneDim * N;
  static constexpr int kImuBuffer = 1024;

  explicit Filter(const FilterConfig& cfg) : cfg_(cfg), update_(cfg) { reset(); }

  Filter(const Filter&) = delete;
  Filter& operator=(const Filter&) = delete;

  /// Start from x0 with IMU covariance P0 (15x15, error order [th, v, p, b_g, b_a]).
  void initialize(const ImuState& x0, const Mat<15, 15>& P0) {
    reset();
    x_ = x0;
    P().template topLeftCorner<15, 15>() = P0;
    initialized_ = true;
  }

  bool initialized() const { return initialized_; }
  const FilterConfig& config() const { return cfg_; }
  const ImuState& imu() const { return x_; }
  const FilterStats& stats() const { return stats_; }
  int num_clones() const { return num_clones_; }

  /// Covariance of the IMU [th, p] error in this filter's error form.
  Mat6 pose_covariance() const {
    Mat6 C;
    const auto Pm = Pc();
    C.template block<3, 3>(0, 0) = Pm.template block<3, 3>(idx::kTh, idx::kTh);
    C.template block<3, 3>(0, 3) = Pm.template block<3, 3>(idx::kTh, idx::kPos);
    C.template block<3, 3>(3, 0) = Pm.template block<3, 3>(idx::kPos, idx::kTh);
    C.template block<3, 3>(3, 3) = Pm.template block<3, 3>(idx::kPos, idx::kPos);
    return C;
  }

  Mat<15, 15> imu_covariance() const { return Pc().template topLeftCorner<15, 15>(); }

  /// The full covariance (propagated cross terms are brought up to date first).
  typename linalg::Buffer<kDim, kDim>::ConstMapT covariance() {
    flush_cross_covariance();
    return Pc();
  }

  /// Clone in slot s (valid if slot_used(s)).
  const CameraClone& clone(int s) const { return clones_[s]; }
  bool slot_used(int s) const { return slot_used_[s]; }

  /// Queue one IMU sample. Rejected samples are counted (stats().imu_rejected) and ignored.
  bool add_imu(const ImuSample& s) {
    const ImuReject why = check_imu(s);
    if (why != ImuReject::kCount) {
      ++stats_.imu_rejected[static_cast<int>(why)];
      if (why == ImuReject::kGap) last_imu_t_ = s.t_ns;  // a gap is reported once, not forever
      return false;
    }
    if (imu_count_ == kImuBuffer) {
      // Bounded memory: propagate through the older half now.
      propagate_to(imu_buf_[(imu_head_ + kImuBuffer / 2) % kImuBuffer].t_ns);
    }
    imu_buf_[(imu_head_ + imu_count_) % kImuBuffer] = s;
    ++imu_count_;
    last_imu_t_ = s.t_ns;
    have_imu_ = true;
    ++stats_.imu_accepted;
    return true;
  }

  /// Propagate state and covariance to time t using the queued IMU samples.
  void propagate_to(TimeNs t);

  /// Process one camera frame at time t with its point observations (undistorted, normalised).
  FrameReport add_frame(TimeNs t, const PointObservation* obs, int count) {
    return add_frame(t, obs, count, nullptr, 0);
  }

  /// Process one camera frame with point and line observations (lines are used when
  /// config().use_lines; their VPs when config().use_vps).
  FrameReport add_frame(TimeNs t, const PointObservation* obs, int count, const LineObservation* lines, int line_count);

  /// Zero-velocity update (zupt_model.hpp, docs/estimator.md "Zero-velocity update") at the filter's
  /// state time: the caller's standstill detector says the platform is at rest. Call propagate_to(t)
  /// first to apply it at time t (add_frame(t, ...) may follow). Gated with the chi-square test at
  /// config().chi2_probability; every outcome is counted (zupt_stats()).
  ZuptResult zero_velocity_update(const ZuptMeasurement& z);

  const ZuptStats& zupt_stats() const { return zupt_stats_; }

 private:
  using PMap = typename linalg::Buffer<kDim, kDim>::MapT;
  using ConstPMap = typename linalg::Buffer<kDim, kDim>::ConstMapT;
  using Update = MsckfUpdate<N, kDim>;

  PMap P() { return p_.m(); }
  ConstPMap Pc() const { return p_.m(); }

  void reset() {
    x_ = ImuState{};
    P().setZero();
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
    if (s.gyro_rad_s.cwiseAbs().maxCoeff() > 50.0 || s.accel_m_s2.cwiseAbs().maxCoeff() > 500.0) {
      return ImuReject::kOutOfRange;
    }
    if (have_imu_ && s.t_ns <= last_imu_t_) return ImuReject::kNonMonotonic;
    if (initialized_ && s.t_ns < x_.t_ns - cfg_.max_imu_gap_ns) return ImuReject::kNonMonotonic;
    if (have_imu_ && s.t_ns - last_imu_t_ > cfg_.max_imu_gap_ns) return ImuReject::kGap;
    return ImuReject::kCount;
  }

  /// One IMU interval [a.t, b.t] with the averaged samples.
  void step(const ImuSample& a, const ImuSample& b);

  /// P_IC <- Phi_acc P_IC for the IMU steps since the last flush (O(N) instead of O(N) per step).
  void flush_cross_covariance();

  /// Observations of one kind into their track store; invalid ones, a full store and a second
  /// observation of a track in the same frame are counted drops (FilterStats::obs_rejected).
  template <typename Store, typename Obs>
  void ingest(Store& store, const Obs* obs, int count) {
    for (int i = 0; i < count; ++i) {
      const Obs& o = obs[i];
      if (!is_valid(o)) {
        ++stats_.obs_rejected[static_cast<int>(ObsReject::kNonFinite)];
        continue;
      }
      const int t = store.find_or_insert(o.track_id);
      if (t < 0) {
        ++stats_.obs_rejected[static_cast<int>(ObsReject::kStoreFull)];
        continue;
      }
      auto& tr = store[t];
      if (tr.has_pending) {
        ++stats_.obs_rejected[static_cast<int>(ObsReject::kDuplicate)];
        continue;
      }
      tr.pending = to_measurement(o);
      tr.has_pending = true;
    }
  }

  int oldest_slot() const {
    int best = -1;
    for (int s = 0; s < N; ++s) {
      if (slot_used_[s] && (best < 0 || slot_seq_[s] < slot_seq_[best])) best = s;
    }
    return best;
  }

  /// Tracks that ended (no observation in this frame), and, when the window is full, tracks that
  /// touch the clone about to be marginalised. Both are used once and then removed.
  template <typename Store, std::size_t Cap>
  int select_tracks(Store& store, std::array<int, Cap>& selected, std::uint64_t oldest_bit, int& rep_short,
                    std::uint64_t& stat_short) {
    int num = 0;
    for (int t = 0; t < Store::kCapacity; ++t) {
      if (!store.active(t)) continue;
      auto& tr = store[t];
      const bool ended = !tr.has_pending;
      const bool touches_oldest = (tr.slot_mask & oldest_bit) != 0;
      if (!ended && !touches_oldest) continue;
      if (tr.count() >= cfg_.min_track_length) {
        selected[num++] = t;
      } else if (ended) {
        ++rep_short;
        ++stat_short;
        store.erase(t);
      } else {
        // Too short but still tracked: drop only the observation on the oldest clone.
        tr.slot_mask &= ~oldest_bit;
      }
    }
    return num;
  }

  /// After a track was used: one with an observation in this frame goes on as a new track.
  template <typename Store>
  static void retire(Store& store, int t) {
    if (store[t].has_pending) {
      store[t].slot_mask = 0;
    } else {
      store.erase(t);
    }
  }

  void run_update(FrameReport& rep);

  void retract(const Vec<kDim>& dx);

  void marginalize_oldest();

  /// Clone the camera pose at the current IMU state into a free slot (paper: clone augmentation).
  void augment(TimeNs t);

  void attach_pending() {
    attach_pending(tracks_);
    attach_pending(line_tracks_);
  }

  template <typename Store>
  void attach_pending(Store& store) {
    const std::uint64_t bit = std::uint64_t{1} << new_slot_;
    for (int t = 0; t < Store::kCapacity; ++t) {
      if (!store.active(t)) continue;
      auto& tr = store[t];
      if (!tr.has_pending) continue;
      tr.obs[new_slot_] = tr.pending;
      tr.slot_mask |= bit;
      tr.has_pending = false;
    }
  }

  FilterConfig cfg_;
  ImuState x_;
  bool initialized_ = false;

  linalg::Buffer<kDim, kDim> p_;
  Mat<15, 15> phi_acc_, phi_, qd_, tmp15_;
  Mat<15, kCloneBlock> cross_;
  Mat<6, kDim> aug_rows_;
  Vec<kDim> dx_;
  bool cross_dirty_ = false;

  std::array<CameraClone, N> clones_;
  std::array<bool, N> slot_used_;
  std::array<std::uint64_t, N> slot_seq_;
  int num_clones_ = 0;
  int new_slot_ = 0;
  std::uint64_t seq_ = 0;
  TimeNs newest_clone_t_ = 0;

  std::array<ImuSample, kImuBuffer> imu_buf_;
  int imu_head_ = 0;
  int imu_count_ = 0;
  ImuSample prev_sample_;
  bool have_prev_ = false;
  bool have_imu_ = false;
  TimeNs last_imu_t_ = 0;

  PointTrackStore<N, MaxTracks> tracks_;
  std::array<int, MaxTracks> selected_;
  int num_selected_ = 0;
  LineTrackStore<N, MaxLineTracks> line_tracks_;
  std::array<int, MaxLineTracks> selected_lines_;
  int num_selected_lines_ = 0;

  linalg::GemmWorkspace ws_;
  Update update_;
  FilterStats stats_;
  ZuptUpdate<kDim> zupt_{cfg_.chi2_probability};  // after cfg_ (declaration order)
  ZuptStats zupt_stats_;
};

// ---- Out-of-class members: the frame-processing path (and through it the MSCKF update) is
// instantiated only where it is needed. Filter<kRobotWindow> (robot_window.hpp) is compiled once, in
// core/estimator/src/filter_20.cpp; other translation units use that instantiation (extern below).

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::propagate_to(TimeNs t) {
  if (!initialized_ || t <= x_.t_ns) return;
  while (imu_count_ > 0 && imu_buf_[imu_head_].t_ns <= t) {
    const ImuSample s = imu_buf_[imu_head_];
    imu_head_ = (imu_head_ + 1) % kImuBuffer;
    --imu_count_;
    if (s.t_ns <= x_.t_ns) {
      prev_sample_ = s;
      have_prev_ = true;
      continue;
    }
    if (!have_prev_) {
      prev_sample_ = s;
      have_prev_ = true;
    }
    step(prev_sample_, s);
    prev_sample_ = s;
  }
  if (t > x_.t_ns) {
    ImuSample end;
    end.t_ns = t;
    if (imu_count_ > 0 && have_prev_) {
      const ImuSample& nxt = imu_buf_[imu_head_];
      const double a = static_cast<double>(t - prev_sample_.t_ns) / static_cast<double>(nxt.t_ns - prev_sample_.t_ns);
      end.gyro_rad_s = (1.0 - a) * prev_sample_.gyro_rad_s + a * nxt.gyro_rad_s;
      end.accel_m_s2 = (1.0 - a) * prev_sample_.accel_m_s2 + a * nxt.accel_m_s2;
    } else if (have_prev_) {
      ++stats_.imu_extrapolations;
      end.gyro_rad_s = prev_sample_.gyro_rad_s;
      end.accel_m_s2 = prev_sample_.accel_m_s2;
    } else if (imu_count_ > 0) {
      end.gyro_rad_s = imu_buf_[imu_head_].gyro_rad_s;
      end.accel_m_s2 = imu_buf_[imu_head_].accel_m_s2;
      prev_sample_ = end;
      prev_sample_.t_ns = x_.t_ns;
      have_prev_ = true;
    } else {
      return;  // no IMU data at all: nothing to propagate with
    }
    if (!have_prev_) {
      prev_sample_ = end;
      have_prev_ = true;
    }
    step(prev_sample_, end);
    prev_sample_ = end;
  }
}

template <int N, int MaxTracks, int MaxLineTracks>
FrameReport Filter<N, MaxTracks, MaxLineTracks>::add_frame(TimeNs t, const PointObservation* obs, int count,
                                                           const LineObservation* lines, int line_count) {
  FrameReport rep;
  if (!initialized_) {
    ++stats_.frames_rejected[static_cast<int>(FrameReject::kNotInitialized)];
    return rep;
  }
  if (t < x_.t_ns || (num_clones_ > 0 && t <= newest_clone_t_)) {
    ++stats_.frames_rejected[static_cast<int>(FrameReject::kTimeBackwards)];
    return rep;
  }
  rep.accepted = true;
  ++stats_.frames;
  propagate_to(t);
  flush_cross_covariance();
  ingest(tracks_, obs, count);
  if (cfg_.use_lines) ingest(line_tracks_, lines, line_count);
  const std::uint64_t oldest_bit = num_clones_ == N ? (std::uint64_t{1} << oldest_slot()) : 0;
  num_selected_ = select_tracks(tracks_, selected_, oldest_bit, rep.tracks_too_short, stats_.tracks_too_short);
  num_selected_lines_ =
      select_tracks(line_tracks_, selected_lines_, oldest_bit, rep.lines_too_short, stats_.lines_too_short);
  run_update(rep);
  if (num_clones_ == N) marginalize_oldest();
  augment(t);
  attach_pending();
  return rep;
}

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::step(const ImuSample& a, const ImuSample& b) {
  const double dt = ns_to_s(b.t_ns - x_.t_ns);
  if (!(dt > 0.0)) return;
  const Vec3 w = 0.5 * (a.gyro_rad_s + b.gyro_rad_s);
  const Vec3 f = 0.5 * (a.accel_m_s2 + b.accel_m_s2);
  propagate_imu_interval(cfg_.error_form, cfg_.imu_noise, cfg_.gravity_in_G, w, f, dt, x_, phi_, qd_);
  x_.t_ns = b.t_ns;
  auto Pii = P().template topLeftCorner<15, 15>();
  tmp15_.noalias() = phi_ * Pii;
  Pii.noalias() = tmp15_ * phi_.transpose();
  Pii += qd_;
  if (num_clones_ > 0) {
    tmp15_.noalias() = phi_ * phi_acc_;
    phi_acc_ = tmp15_;
    cross_dirty_ = true;
  }
}

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::flush_cross_covariance() {
  if (!cross_dirty_) return;
  auto Pm = P();
  linalg::gemm(ws_, linalg::Op::kNone, linalg::Op::kNone, 15, kCloneBlock, 15, 1.0, phi_acc_.data(), 15,
               Pm.data() + static_cast<std::ptrdiff_t>(15) * kDim, kDim, 0.0, cross_.data(), 15);
  Pm.template block<15, kCloneBlock>(0, 15) = cross_;
  Pm.template block<kCloneBlock, 15>(15, 0) = cross_.transpose();
  phi_acc_.setIdentity();
  cross_dirty_ = false;
}

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::run_update(FrameReport& rep) {
  update_.begin();
  for (int i = 0; i < num_selected_; ++i) {
    const int t = selected_[i];
    const typename Update::TrackResult res = update_.add_track(cfg_.error_form, tracks_[t], clones_, Pc(), ws_);
    if (res.status == Update::TrackStatus::kUsed) {
      ++rep.tracks_used;
      ++stats_.tracks_used;
      rep.rows_stacked += res.rows;
    } else if (res.status == Update::TrackStatus::kChi2) {
      ++rep.tracks_chi2;
      ++stats_.tracks_chi2;
    } else {
      ++rep.tracks_geometry;
      ++stats_.tracks_geometry[static_cast<int>(res.geometry)];
    }
    retire(tracks_, t);
  }
  for (int i = 0; i < num_selected_lines_; ++i) {
    const int t = selected_lines_[i];
    typename Update::LineTrackResult res =
        update_.add_line_track(cfg_.error_form, cfg_.line_error_form, line_tracks_[t], clones_, Pc(), cfg_.use_vps);
    if (res.status == Update::TrackStatus::kChi2 && res.vp_rows > 0) {
      // The VP rows are gated with their line: a track that fails with them (a line assigned to the
      // wrong VP, or a VP off by more than its sigma) is tried once more as a plain line track.
      res = update_.add_line_track(cfg_.error_form, cfg_.line_error_form, line_tracks_[t], clones_, Pc(), false);
      if (res.status == Update::TrackStatus::kUsed) {
        ++rep.lines_vp_dropped;
        ++stats_.lines_vp_dropped;
      }
    }
    if (res.status == Update::TrackStatus::kUsed) {
      ++rep.lines_used;
      ++stats_.lines_used;
      rep.rows_stacked += res.rows;
      rep.vp_rows += res.vp_rows;
      stats_.vp_rows += static_cast<std::uint64_t>(res.vp_rows);
    } else if (res.status == Update::TrackStatus::kChi2) {
      ++rep.lines_chi2;
      ++stats_.lines_chi2;
    } else {
      ++rep.lines_geometry;
      ++stats_.lines_geometry[static_cast<int>(res.geometry)];
    }
    retire(line_tracks_, t);
  }
  if (rep.tracks_used == 0 && rep.lines_used == 0) return;
  const int rows = update_.compress();
  rep.rows_compressed = rows;
  if (rows == 0) return;
  if (!update_.apply(P(), ws_, dx_)) {
    ++stats_.update_failures;
    return;
  }
  retract(dx_);
  rep.updated = true;
  ++stats_.updates;
}

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::retract(const Vec<kDim>& dx) {
  retract_imu(cfg_.error_form, dx.template head<15>(), x_);
  for (int s = 0; s < N; ++s) {
    if (!slot_used_[s]) continue;
    const int c = idx::clone(s);
    retract_rt(cfg_.error_form, dx.template segment<3>(c), dx.template segment<3>(c + 3), clones_[s].R_G_C,
               clones_[s].p_C_in_G);
  }
}

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::marginalize_oldest() {
  const int s = oldest_slot();
  if (s < 0) return;
  auto Pm = P();
  const int c = idx::clone(s);
  Pm.template middleRows<6>(c).setZero();
  Pm.template middleCols<6>(c).setZero();
  slot_used_[s] = false;
  --num_clones_;
  // Remaining observations on that slot (tracks too short to use) are dropped with it.
  const std::uint64_t bit = std::uint64_t{1} << s;
  for (int t = 0; t < MaxTracks; ++t) {
    if (tracks_.active(t)) tracks_[t].slot_mask &= ~bit;
  }
  for (int t = 0; t < MaxLineTracks; ++t) {
    if (line_tracks_.active(t)) line_tracks_[t].slot_mask &= ~bit;
  }
}

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::augment(TimeNs t) {
  int s = 0;
  while (s < N && slot_used_[s]) ++s;
  const Mat3& R = x_.R_G_I;
  CameraClone& c = clones_[s];
  c.t_ns = t;
  c.R_G_C = so3::normalized(R * cfg_.T_I_C.R_I_C);
  c.p_C_in_G = x_.p_I_in_G + R * cfg_.T_I_C.p_C_in_I;

  // Clone error = J * IMU error. Invariant: [th; p] (state independent). Standard:
  // d_pC = d_p - [R p_C_in_I]x d_th.
  auto Pm = P();
  const int ci = idx::clone(s);
  aug_rows_.template topRows<3>() = Pm.template middleRows<3>(idx::kTh);
  aug_rows_.template bottomRows<3>() = Pm.template middleRows<3>(idx::kPos);
  if (cfg_.error_form == ErrorForm::kStandard) {
    const Mat3 M = so3::hat(R * cfg_.T_I_C.p_C_in_I);
    aug_rows_.template bottomRows<3>() -= M.lazyProduct(Pm.template middleRows<3>(idx::kTh));
  }
  Mat6 corner;
  corner.template leftCols<3>() = aug_rows_.template middleCols<3>(idx::kTh);
  corner.template rightCols<3>() = aug_rows_.template middleCols<3>(idx::kPos);
  if (cfg_.error_form == ErrorForm::kStandard) {
    const Mat3 M = so3::hat(R * cfg_.T_I_C.p_C_in_I);
    corner.template rightCols<3>() -= corner.template leftCols<3>() * M.transpose();
  }
  Pm.template middleRows<6>(ci) = aug_rows_;
  Pm.template middleCols<6>(ci) = aug_rows_.transpose();
  Pm.template block<6, 6>(ci, ci) = 0.5 * (corner + corner.transpose());
  slot_used_[s] = true;
  slot_seq_[s] = ++seq_;
  ++num_clones_;
  newest_clone_t_ = t;
  new_slot_ = s;
}

template <int N, int MaxTracks, int MaxLineTracks>
ZuptResult Filter<N, MaxTracks, MaxLineTracks>::zero_velocity_update(const ZuptMeasurement& z) {
  ZuptResult res;
  if (initialized_) {
    flush_cross_covariance();
    res = zupt_.update(cfg_.error_form, x_, P(), ws_, z, dx_);
    if (res.status == ZuptStatus::kApplied) retract(dx_);
  }
  zupt_stats_.count(res.status);
  return res;
}

extern template class Filter<kRobotWindow>;

}  // namespace plv
