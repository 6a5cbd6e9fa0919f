// The dynamic initializer: input buffers, window assembly and the sequence of tests and solves
// (docs/init.md). The steps live in dynamic_init_{imu,parallax,linear,refine}.cpp.
//
// GCC 12.0-12.2 false positive in its own AVX-512 headers (CMakeLists.txt, PLV_NATIVE): "'__Y' is used
// uninitialized" in avx512fintrin.h through Eigen's SelfAdjointEigenSolver<12x12>, depending on this file's
// inlining. Only this translation unit, only those compilers.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12 && __GNUC_MINOR__ < 3
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include "plv/init/dynamic_init.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "dynamic_init_workspace.hpp"
#include "plv/estimator/chi2.hpp"
#include "plv/estimator/so3.hpp"
#include "plv/init/gravity_alignment.hpp"

namespace plv::init {

using detail::kParams;
using detail::Mat12;
using detail::Vec12;

const char* to_string(DynamicInitStatus s) {
  switch (s) {
    case DynamicInitStatus::kOk: return "ok";
    case DynamicInitStatus::kNotEnoughData: return "window not covered by frames and IMU samples yet";
    case DynamicInitStatus::kTooFewTracks: return "too few tracks";
    case DynamicInitStatus::kLowParallax: return "too little parallax";
    case DynamicInitStatus::kPureRotation: return "pure rotation (no translational parallax)";
    case DynamicInitStatus::kNoExcitation: return "too little excitation (scale / velocity unobservable)";
    case DynamicInitStatus::kBadGravity: return "alignment failed or |g| far from gravity";
    case DynamicInitStatus::kIllConditioned: return "ill-conditioned (posterior sigma over bound)";
    case DynamicInitStatus::kLargeResidual: return "reprojection residuals over the chi-square bound";
    case DynamicInitStatus::kImplausibleSpeed: return "speed over bound";
  }
  return "?";
}

DynamicInitializer::DynamicInitializer(const FilterConfig& filter, const DynamicInitConfig& cfg)
    : filter_(filter),
      cfg_(cfg),
      frames_(std::make_unique<std::array<FrameSlot, kFrameCapacity>>()),
      imu_(std::make_unique<std::array<ImuSample, kImuCapacity>>()),
      ws_(std::make_unique<DynamicInitWorkspace>()) {}

DynamicInitializer::~DynamicInitializer() = default;

void DynamicInitializer::reset() {
  frame_head_ = frame_count_ = 0;
  imu_head_ = imu_count_ = 0;
}

void DynamicInitializer::add_imu(const ImuSample& s) {
  if (!s.gyro_rad_s.allFinite() || !s.accel_m_s2.allFinite()) {
    ++stats_.imu_non_finite;
    return;
  }
  if (imu_count_ > 0 && s.t_ns <= (*imu_)[(imu_head_ + imu_count_ - 1) % kImuCapacity].t_ns) {
    ++stats_.imu_not_increasing;
    return;
  }
  if (imu_count_ == kImuCapacity) {
    imu_head_ = (imu_head_ + 1) % kImuCapacity;
    --imu_count_;
  }
  (*imu_)[(imu_head_ + imu_count_) % kImuCapacity] = s;
  ++imu_count_;
  ++stats_.imu_accepted;
}

int DynamicInitializer::add_frame(TimeNs t_ns, const PointObservation* obs, int n) {
  if (frame_count_ > 0 && t_ns <= (*frames_)[(frame_head_ + frame_count_ - 1) % kFrameCapacity].t_ns) {
    ++stats_.frames_not_increasing;
    return 0;
  }
  if (frame_count_ == kFrameCapacity) {
    frame_head_ = (frame_head_ + 1) % kFrameCapacity;
    --frame_count_;
  }
  FrameSlot& f = (*frames_)[(frame_head_ + frame_count_) % kFrameCapacity];
  ++frame_count_;
  ++stats_.frames_accepted;
  f.t_ns = t_ns;
  f.n = 0;
  for (int i = 0; i < n && obs != nullptr; ++i) {
    const PointObservation& o = obs[i];
    if (!is_valid(o)) {
      ++stats_.obs_invalid;
      continue;
    }
    bool dup = false;
    for (int j = 0; j < f.n && !dup; ++j) dup = f.obs[j].track_id == o.track_id;
    if (dup) {
      ++stats_.obs_duplicate;
      continue;
    }
    if (f.n == kMaxObsPerFrame) {
      ++stats_.obs_overflow;
      continue;
    }
    f.obs[f.n++] = o;
  }
  stats_.obs_accepted += static_cast<std::uint64_t>(f.n);
  return f.n;
}

namespace {

/// sqrt of the largest eigenvalue of a symmetric 3x3 block.
double max_sigma3(const Mat3& P) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(0.5 * (P + P.transpose()), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(eig.eigenvalues()(2), 0.0));
}

/// sqrt of the largest eigenvalue of a symmetric 2x2 block.
double max_sigma2(const Mat2& P) {
  const double m = 0.5 * (P(0, 0) + P(1, 1));
  const double d = std::sqrt(0.25 * (P(0, 0) - P(1, 1)) * (P(0, 0) - P(1, 1)) + P(0, 1) * P(1, 0));
  return std::sqrt(std::max(m + d, 0.0));
}

double correlation_condition(const Mat12& S) {
  Vec12 d = S.diagonal();
  for (int i = 0; i < kParams; ++i) d(i) = d(i) > 0.0 ? 1.0 / std::sqrt(d(i)) : 0.0;
  const Mat12 C = d.asDiagonal() * S * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Mat12> eig(C, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(kParams - 1);
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

}  // namespace

DynamicInitResult DynamicInitializer::try_initialize(TimeNs t) {
  DynamicInitResult r;
  DynamicInitDiagnostics& dg = r.diag;
  DynamicInitWorkspace& ws = *ws_;
  ws.steps.valid = false;  // a new window
  const double G = filter_.gravity_in_G.norm();
  const double sigma = filter_.pixel_sigma_norm;

  // 1. The window: the newest frames (at most kMaxFrames) in [t - W, t], in time order.
  const TimeNs t_begin = t - s_to_ns(cfg_.window_s);
  int newest = frame_count_ - 1;
  while (newest >= 0 && (*frames_)[(frame_head_ + newest) % kFrameCapacity].t_ns > t) --newest;
  int oldest = newest;
  while (oldest - 1 >= 0 && newest - (oldest - 1) < kMaxFrames &&
         (*frames_)[(frame_head_ + oldest - 1) % kFrameCapacity].t_ns >= t_begin) {
    --oldest;
  }
  ws.nf = newest < 0 ? 0 : newest - oldest + 1;
  dg.frames = ws.nf;
  if (ws.nf < std::max(cfg_.min_frames, 3)) return r;
  for (int k = 0; k < ws.nf; ++k) ws.t_ns[k] = (*frames_)[(frame_head_ + oldest + k) % kFrameCapacity].t_ns;
  dg.window_s = ns_to_s(ws.t_ns[ws.nf - 1] - ws.t_ns[0]);
  const TimeNs frame_gap = (ws.t_ns[ws.nf - 1] - ws.t_ns[0]) / (ws.nf - 1);
  if (ws.t_ns[0] > t_begin + 2 * frame_gap) return r;  // the buffer does not reach back to t - W yet
  r.t_first_ns = ws.t_ns[0];

  // IMU samples from the last one at or before the first frame to the first one at or after the last.
  int i0 = -1, i1 = -1;
  for (int i = 0; i < imu_count_; ++i) {
    const TimeNs ti = (*imu_)[(imu_head_ + i) % kImuCapacity].t_ns;
    if (ti <= ws.t_ns[0]) i0 = i;
    if (ti >= ws.t_ns[ws.nf - 1] && i1 < 0) i1 = i;
  }
  if (i0 < 0 || i1 < 0) return r;
  ws.nimu = 0;
  for (int i = i0; i <= i1; ++i) {
    ws.imu[ws.nimu] = (*imu_)[(imu_head_ + i) % kImuCapacity];
    if (ws.nimu > 0 && ws.imu[ws.nimu].t_ns - ws.imu[ws.nimu - 1].t_ns > filter_.max_imu_gap_ns) return r;
    ++ws.nimu;
  }
  dg.imu_samples = ws.nimu;

  // Tracks: every observation of the window by track id; the longest with enough views.
  ws.store.clear();
  for (int k = 0; k < ws.nf; ++k) {
    const FrameSlot& f = (*frames_)[(frame_head_ + oldest + k) % kFrameCapacity];
    for (int j = 0; j < f.n; ++j) {
      const int idx = ws.store.find_or_insert(f.obs[j].track_id);
      if (idx < 0) continue;  // more distinct ids than kMaxCandidates: the rest are not candidates
      ws.store[idx].slot_mask |= 1ULL << k;
      ws.store[idx].obs[k] = f.obs[j].uv;
    }
  }
  int nc = 0;
  for (int i = 0; i < detail::DI::kMaxCandidates; ++i) {
    if (ws.store.active(i) && ws.store[i].count() >= cfg_.min_track_views) ws.order[nc++] = i;
  }
  dg.candidate_tracks = nc;
  std::sort(ws.order.begin(), ws.order.begin() + nc, [&](int a, int b) {
    const int ca = ws.store[a].count(), cb = ws.store[b].count();
    return ca != cb ? ca > cb : ws.store[a].id < ws.store[b].id;
  });
  ws.ntr = std::min(nc, kMaxTracks);
  for (int i = 0; i < ws.ntr; ++i) {
    detail::WindowTrack& w = ws.tr[i];
    const std::uint64_t m = ws.store[ws.order[i]].slot_mask;
    w.index = ws.order[i];
    w.views = __builtin_popcountll(m);
    w.first = __builtin_ctzll(m);
    w.last = 63 - __builtin_clzll(m);
    w.active = true;
  }
  dg.tracks = ws.ntr;
  if (ws.ntr < cfg_.min_tracks) {
    r.status = DynamicInitStatus::kTooFewTracks;
    return r;
  }

  // 2. Pure rotation / no parallax: refused when the rotation-only hypothesis explains the window.
  detail::RotationOnlyInput rin;
  rin.b_g_prior = cfg_.gyro_bias_prior;
  rin.sigma_b_g_prior = cfg_.sigma_gyro_bias_prior_rad_s;
  rin.sigma_norm = sigma;
  rin.track_gate_probability = cfg_.track_gate_probability;
  rin.residual_probability = cfg_.residual_probability;
  rin.max_outlier_fraction = cfg_.max_outlier_fraction;
  const detail::ParallaxResult par = detail::measure_parallax(ws, filter_.T_I_C, rin);
  if (!par.ok) return r;
  dg.rotation_only_chi2 = par.rotation_only_chi2;
  dg.rotation_only_chi2_bound = par.rotation_only_chi2_bound;
  dg.rotation_only_dof = par.rotation_only_dof;
  dg.rotation_only_outliers = par.rotation_only_outliers;
  dg.compensated_parallax_rad = par.compensated_rad;
  dg.raw_parallax_rad = par.raw_parallax_rad;
  dg.rotation_rad = par.rotation_rad;
  dg.min_parallax_rad = cfg_.parallax_ratio * std::sqrt(2.0) * sigma;
  const DynamicInitStatus no_parallax =
      par.raw_parallax_rad >= dg.min_parallax_rad ? DynamicInitStatus::kPureRotation : DynamicInitStatus::kLowParallax;
  if (par.rotation_explains) {
    r.status = no_parallax;
    return r;
  }

  // 3. Excitation.
  const detail::ExcitationResult ex =
      detail::measure_excitation(ws, cfg_.gyro_bias_prior, filter_.imu_noise, G, cfg_.excitation_probability);
  dg.excitation_m_s2 = ex.rms_m_s2;
  dg.excitation_chi2 = ex.chi2;
  dg.excitation_chi2_bound = ex.chi2_bound;
  if (!ex.ok) return r;
  if (!ex.excited) {
    r.status = DynamicInitStatus::kNoExcitation;
    return r;
  }

  // 4. Linear alignment; |g| of the unconstrained solution as the metric check.
  // Two candidate gyro biases: the prior and the rotation-only fit of the parallax step (close to the truth
  // when the rotation dominates the flow, biased by translation otherwise). The one whose solution keeps more
  // tracks in front of the cameras wins (ties: |g| closer to gravity).
  std::array<bool, kMaxTracks> active_before{};
  for (int i = 0; i < ws.ntr; ++i) active_before[i] = ws.tr[i].active;
  auto alive = [&] {
    int n = 0;
    for (int i = 0; i < ws.ntr; ++i) n += ws.tr[i].active ? 1 : 0;
    return n;
  };
  Vec3 b_g_linear = par.b_g_rotation_only;
  detail::LinearResult lin = detail::linear_alignment(ws, filter_.T_I_C, b_g_linear, G);
  const int alive_fit = lin.ok ? alive() : -1;
  for (int i = 0; i < ws.ntr; ++i) ws.tr[i].active = active_before[i];
  const detail::LinearResult lin_prior = detail::linear_alignment(ws, filter_.T_I_C, cfg_.gyro_bias_prior, G);
  const int alive_prior = lin_prior.ok ? alive() : -1;
  const bool prior_wins =
      alive_prior > alive_fit || (alive_prior == alive_fit && std::abs(lin_prior.gravity_norm_unconstrained - G) <=
                                                                  std::abs(lin.gravity_norm_unconstrained - G));
  if (prior_wins) {
    lin = lin_prior;
    b_g_linear = cfg_.gyro_bias_prior;
  } else {
    for (int i = 0; i < ws.ntr; ++i) ws.tr[i].active = active_before[i];
    lin = detail::linear_alignment(ws, filter_.T_I_C, b_g_linear, G);  // restore its features
  }
  dg.gravity_norm_linear = lin.gravity_norm_unconstrained;
  dg.scale = lin.gravity_norm_unconstrained / G;
  dg.condition_linear = lin.condition;
  if (!lin.ok || std::abs(dg.scale - 1.0) > cfg_.gravity_norm_tolerance) {
    r.status = DynamicInitStatus::kBadGravity;
    return r;
  }
  int active = 0;
  for (int i = 0; i < ws.ntr; ++i) active += ws.tr[i].active ? 1 : 0;
  if (active < cfg_.min_tracks) {
    r.status = DynamicInitStatus::kTooFewTracks;
    return r;
  }

  // Into G: gravity along -z, the heading of the most horizontal body axis zero.
  Mat3 R_G_I0 = gravity_alignment(lin.g_in_I0.normalized(), filter_.gravity_in_G.normalized());
  int axis = 0;
  for (int j = 1; j < 3; ++j) {
    if (std::abs(R_G_I0(2, j)) < std::abs(R_G_I0(2, axis))) axis = j;
  }
  R_G_I0 = so3::normalized(so3::Exp(Vec3(0.0, 0.0, -detail::heading(R_G_I0, axis))) * R_G_I0);
  for (int i = 0; i < ws.ntr; ++i) ws.tr[i].p_f = R_G_I0 * ws.tr[i].p_f;
  ImuState x_first;
  x_first.t_ns = ws.t_ns[0];
  x_first.R_G_I = R_G_I0;
  x_first.v_I_in_G = R_G_I0 * lin.v_in_I0;
  x_first.b_g = b_g_linear;
  r.yaw_axis = axis;

  // 5. Refinement.
  const detail::RefineResult ref = detail::refine(ws, detail::RefineInput{&filter_, &cfg_, axis}, x_first);
  dg.iterations = ref.iterations;
  dg.outlier_tracks = ref.outliers;
  dg.tracks = ref.tracks;
  // Many outliers first: the model does not fit (a wrong local minimum, or bad data), whatever is left.
  // The refinement stops as soon as that holds (after a gating round), so the chi-square is not computed.
  if (ref.too_many_outliers) {
    r.status = DynamicInitStatus::kLargeResidual;
    return r;
  }
  if (!ref.ok) {
    r.status = DynamicInitStatus::kIllConditioned;
    return r;
  }
  r.R_G_I_first = x_first.R_G_I;
  dg.chi2 = ref.chi2;
  dg.chi2_dof = 2 * ref.observations - 3 * ref.tracks - (kParams - 1);
  dg.residual_rms_sigmas = ref.observations > 0 ? std::sqrt(ref.chi2 / (2.0 * ref.observations)) : 0.0;
  if (ref.tracks < cfg_.min_tracks) {
    r.status = DynamicInitStatus::kTooFewTracks;
    return r;
  }
  if (dg.chi2_dof < 1) {
    r.status = DynamicInitStatus::kLargeResidual;
    return r;
  }
  dg.chi2_bound = chi2_quantile(cfg_.residual_probability, dg.chi2_dof);
  if (dg.chi2 > dg.chi2_bound) {
    r.status = DynamicInitStatus::kLargeResidual;
    return r;
  }
  // The parallax the solution rests on: the depth precision of the refined tracks' triangulation (step 5b).
  if (!detail::integrate_window(ws, x_first, filter_.gravity_in_G, ws.xs.data())) return r;
  const detail::TriangulationResult tri = detail::triangulation_precision(ws, filter_.T_I_C, sigma);
  dg.parallax_rad = tri.parallax_rad;
  dg.depth_rel_sigma = tri.depth_rel_sigma;
  dg.max_depth_rel_sigma = 1.0 / cfg_.parallax_ratio;
  if (!(dg.depth_rel_sigma <= dg.max_depth_rel_sigma)) {
    r.status = no_parallax;
    return r;
  }
  dg.condition_refined = correlation_condition(ref.information);
  const Eigen::LDLT<Mat12> ldlt(ref.information);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) {
    r.status = DynamicInitStatus::kIllConditioned;
    return r;
  }
  const Mat12 Sigma = ldlt.solve(Mat12::Identity());

  // 6. The state at the newest frame and its covariance in each error form: P = J Sigma J^T with J the
  // derivative of imu_error(form, x_N(y + d), x_N(y)) (central differences); the position is the gauge.
  // (Steps rebuilt for x_first.b_g, then through their cached rotation increments: the b_g columns integrate
  // in full.)
  ws.steps.valid = false;
  if (!detail::prepare_window_steps(ws, x_first.b_g) ||
      !detail::integrate_window(ws, x_first, filter_.gravity_in_G, ws.xs.data())) {
    return r;
  }
  const ImuState xN = ws.xs[ws.nf - 1];
  std::array<Mat<15, kParams>, 2> J;
  std::array<Mat<15, 15>, 2> P;
  for (int form = 0; form < 2; ++form) {
    const ErrorForm ef = form == 0 ? ErrorForm::kRightInvariant : ErrorForm::kStandard;
    constexpr double kEps = 1e-6;
    for (int j = 0; j < kParams; ++j) {
      if (!detail::integrate_window(ws, detail::perturb(x_first, kEps * Vec12::Unit(j)), filter_.gravity_in_G,
                                    ws.xs_pert.data())) {
        return r;
      }
      const Vec<15> ep = imu_error(ef, ws.xs_pert[ws.nf - 1], xN);
      if (!detail::integrate_window(ws, detail::perturb(x_first, -kEps * Vec12::Unit(j)), filter_.gravity_in_G,
                                    ws.xs_pert.data())) {
        return r;
      }
      J[form].col(j) = (ep - imu_error(ef, ws.xs_pert[ws.nf - 1], xN)) / (2.0 * kEps);
    }
    P[form] = J[form] * Sigma * J[form].transpose();
  }
  // The IMU white noise's share (the refinement treats the readings as exact).
  detail::add_imu_noise_covariance(ws, filter_, x_first, Sigma, J.data(), P.data());
  // The biases random-walk over the window while the refinement holds them constant: the newest frame's
  // bias differs from the window's by up to the walk over the window, sigma_w^2 T per axis.
  const double T = ns_to_s(ws.t_ns[ws.nf - 1] - ws.t_ns[0]);
  const ImuNoise& nz = filter_.imu_noise;
  for (int form = 0; form < 2; ++form) {
    P[form].block<3, 3>(idx::kBg, idx::kBg) += nz.gyro_random_walk * nz.gyro_random_walk * T * Mat3::Identity();
    P[form].block<3, 3>(idx::kBa, idx::kBa) += nz.accel_random_walk * nz.accel_random_walk * T * Mat3::Identity();
    P[form].middleRows<3>(idx::kPos).setZero();
    P[form].middleCols<3>(idx::kPos).setZero();
    P[form].block<3, 3>(idx::kPos, idx::kPos) = cfg_.sigma_position_m * cfg_.sigma_position_m * Mat3::Identity();
    P[form] = 0.5 * (P[form] + P[form].transpose());
  }
  r.P0_invariant = P[0];
  r.P0_standard = P[1];
  r.P0 = filter_.error_form == ErrorForm::kRightInvariant ? r.P0_invariant : r.P0_standard;
  r.x0 = xN;
  r.x0.t_ns = ws.t_ns[ws.nf - 1];
  r.x0.p_I_in_G = Vec3::Zero();
  r.p_I_first_in_G = -xN.p_I_in_G;  // p_I0 = 0 in the solve

  // 7. Plausibility.
  dg.sigma_tilt_rad = max_sigma2(r.P0_standard.block<2, 2>(idx::kTh, idx::kTh));
  dg.sigma_velocity_m_s = max_sigma3(r.P0_standard.block<3, 3>(idx::kVel, idx::kVel));
  dg.sigma_gyro_bias_rad_s = max_sigma3(r.P0_standard.block<3, 3>(idx::kBg, idx::kBg));
  if (dg.sigma_velocity_m_s > cfg_.max_sigma_velocity_m_s) {
    r.status = DynamicInitStatus::kNoExcitation;
    return r;
  }
  if (dg.sigma_tilt_rad > cfg_.max_sigma_tilt_rad || dg.sigma_gyro_bias_rad_s > cfg_.max_sigma_gyro_bias_rad_s) {
    r.status = DynamicInitStatus::kIllConditioned;
    return r;
  }
  if (!(r.x0.v_I_in_G.norm() <= cfg_.max_speed_m_s)) {
    r.status = DynamicInitStatus::kImplausibleSpeed;
    return r;
  }
  r.status = DynamicInitStatus::kOk;
  return r;
}

}  // namespace plv::init
