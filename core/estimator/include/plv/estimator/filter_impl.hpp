#pragma once
// Filter's member bodies (interface: filter.hpp; the equations and the frame recipe:
// docs/estimator.md). Include this only where a filter is instantiated: Filter<20> in
// core/estimator/src/filter_20.cpp (every other user of Filter<20> sees the extern declaration in
// filter.hpp and links plv::filter), other window sizes in the test or benchmark that runs them.
// The small track helpers are `inline`, as they were when defined in the class body; the per-frame
// members are not (one copy per instantiation).
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "plv/estimator/filter.hpp"
#include "plv/estimator/imu_propagator.hpp"
#include "plv/estimator/linalg/gemm.hpp"
#include "plv/estimator/msckf_update_impl.hpp"
#include "plv/estimator/so3.hpp"

namespace plv {

// ---- Track helpers of add_frame().

template <int N, int MaxTracks, int MaxLineTracks>
template <typename Store, typename Obs>
inline void Filter<N, MaxTracks, MaxLineTracks>::ingest(Store& store, const Obs* obs, int count) {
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

template <int N, int MaxTracks, int MaxLineTracks>
inline int Filter<N, MaxTracks, MaxLineTracks>::oldest_slot() const {
  int best = -1;
  for (int s = 0; s < N; ++s) {
    if (slot_used_[s] && (best < 0 || slot_seq_[s] < slot_seq_[best])) best = s;
  }
  return best;
}

template <int N, int MaxTracks, int MaxLineTracks>
template <typename Store, std::size_t Cap>
inline int Filter<N, MaxTracks, MaxLineTracks>::select_tracks(Store& store, std::array<int, Cap>& selected,
                                                              std::uint64_t oldest_bit, std::uint64_t& stat_short) {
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
      ++stat_short;
      store.erase(t);
    } else {
      // Too short but still tracked: drop only the observation on the oldest clone.
      tr.slot_mask &= ~oldest_bit;
    }
  }
  return num;
}

template <int N, int MaxTracks, int MaxLineTracks>
template <typename Store>
inline void Filter<N, MaxTracks, MaxLineTracks>::retire(Store& store, int t) {
  if (store[t].has_pending) {
    store[t].slot_mask = 0;
  } else {
    store.erase(t);
  }
}

template <int N, int MaxTracks, int MaxLineTracks>
inline void Filter<N, MaxTracks, MaxLineTracks>::attach_pending() {
  attach_pending(tracks_);
  attach_pending(line_tracks_);
}

template <int N, int MaxTracks, int MaxLineTracks>
template <typename Store>
inline void Filter<N, MaxTracks, MaxLineTracks>::attach_pending(Store& store) {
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

// ---- The per-frame path.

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
  // The recipe of docs/estimator.md, "Frame processing order"; the report is this frame's change of
  // the counters (frame_report()).
  const FilterStats before = stats_;
  if (!initialized_) {
    ++stats_.frames_rejected[static_cast<int>(FrameReject::kNotInitialized)];
    return frame_report(before, stats_);
  }
  if (t < x_.t_ns || (num_clones_ > 0 && t <= newest_clone_t_)) {
    ++stats_.frames_rejected[static_cast<int>(FrameReject::kTimeBackwards)];
    return frame_report(before, stats_);
  }
  ++stats_.frames;
  // 1. Propagate to the frame time (eq. 4).
  propagate_to(t);
  // 2. Bring the IMU-clone cross-covariance P_IC up to date.
  flush_cross_covariance();
  // 3. Queue the frame's observations on their tracks.
  ingest(tracks_, obs, count);
  if (cfg_.use_lines) ingest(line_tracks_, lines, line_count);
  // 4. Select the tracks that ended and, when the window is full, those on the oldest clone.
  const std::uint64_t oldest_bit = num_clones_ == N ? (std::uint64_t{1} << oldest_slot()) : 0;
  num_selected_ = select_tracks(tracks_, selected_, oldest_bit, stats_.tracks_too_short);
  num_selected_lines_ = select_tracks(line_tracks_, selected_lines_, oldest_bit, stats_.lines_too_short);
  // 5. One update with all of them (docs/estimator.md "Update", steps 1-7).
  run_update();
  // 6. Marginalise the oldest clone if the window is full.
  if (num_clones_ == N) marginalize_oldest();
  // 7. Clone the new camera pose and attach the queued observations to it.
  augment(t);
  attach_pending();
  return frame_report(before, stats_);
}

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::step(const ImuSample& a, const ImuSample& b) {
  const double dt = ns_to_s(b.t_ns - x_.t_ns);
  if (!(dt > 0.0)) return;
  const Vec3 w = 0.5 * (a.gyro_rad_s + b.gyro_rad_s);
  const Vec3 f = 0.5 * (a.accel_m_s2 + b.accel_m_s2);
  propagate_imu_interval(cfg_.error_form, cfg_.imu_noise, cfg_.gravity_in_G, w, f, dt, x_, phi_, qd_);
  x_.t_ns = b.t_ns;
  auto Pii = cov().template topLeftCorner<15, 15>();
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
  auto Pm = cov();
  linalg::gemm(ws_, linalg::Op::kNone, linalg::Op::kNone, 15, kCloneBlock, 15, 1.0, phi_acc_.data(), 15,
               Pm.data() + static_cast<std::ptrdiff_t>(15) * kDim, kDim, 0.0, cross_.data(), 15);
  Pm.template block<15, kCloneBlock>(0, 15) = cross_;
  Pm.template block<kCloneBlock, 15>(15, 0) = cross_.transpose();
  phi_acc_.setIdentity();
  cross_dirty_ = false;
}

template <int N, int MaxTracks, int MaxLineTracks>
void Filter<N, MaxTracks, MaxLineTracks>::run_update() {
  update_.begin();
  const std::uint64_t used_before = stats_.tracks_used + stats_.lines_used;
  // Steps 1-4 per point track.
  for (int i = 0; i < num_selected_; ++i) {
    const int t = selected_[i];
    const typename Update::TrackResult res = update_.add_track(cfg_.error_form, tracks_[t], clones_, cov_view(), ws_);
    if (res.status == Update::TrackStatus::kUsed) {
      ++stats_.tracks_used;
      stats_.rows_stacked += static_cast<std::uint64_t>(res.rows);
    } else if (res.status == Update::TrackStatus::kChi2) {
      ++stats_.tracks_chi2;
    } else {
      ++stats_.tracks_geometry[static_cast<int>(res.geometry)];
    }
    retire(tracks_, t);
  }
  // Steps 1-4 per line track (with its VPs).
  for (int i = 0; i < num_selected_lines_; ++i) {
    const int t = selected_lines_[i];
    typename Update::LineTrackResult res = update_.add_line_track(cfg_.error_form, cfg_.line_error_form,
                                                                  line_tracks_[t], clones_, cov_view(), cfg_.use_vps);
    if (res.status == Update::TrackStatus::kChi2 && res.vp_rows > 0) {
      // The VP rows are gated with their line: a track that fails with them (a line assigned to the
      // wrong VP, or a VP off by more than its sigma) is tried once more as a plain line track.
      res = update_.add_line_track(cfg_.error_form, cfg_.line_error_form, line_tracks_[t], clones_, cov_view(), false);
      if (res.status == Update::TrackStatus::kUsed) ++stats_.lines_vp_dropped;
    }
    if (res.status == Update::TrackStatus::kUsed) {
      ++stats_.lines_used;
      stats_.rows_stacked += static_cast<std::uint64_t>(res.rows);
      stats_.vp_rows += static_cast<std::uint64_t>(res.vp_rows);
    } else if (res.status == Update::TrackStatus::kChi2) {
      ++stats_.lines_chi2;
    } else {
      ++stats_.lines_geometry[static_cast<int>(res.geometry)];
    }
    retire(line_tracks_, t);
  }
  if (stats_.tracks_used + stats_.lines_used == used_before) return;
  // Step 5: compression.
  const int rows = update_.compress();
  stats_.rows_compressed += static_cast<std::uint64_t>(rows);
  if (rows == 0) return;
  // Step 6: the EKF update; step 7: the retraction.
  if (!update_.apply(cov(), ws_, dx_)) {
    ++stats_.update_failures;
    return;
  }
  retract(dx_);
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
  auto Pm = cov();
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
  auto Pm = cov();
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
    res = zupt_.update(cfg_.error_form, x_, cov(), ws_, z, dx_);
    if (res.status == ZuptStatus::kApplied) retract(dx_);
  }
  zupt_stats_.count(res.status);
  return res;
}

}  // namespace plv
