#pragma once
// The dynamic initializer's solver buffers and its steps (docs/init.md). Internal to core/init.
// One DynamicInitWorkspace is allocated by the initializer's constructor; the steps only use it.
#include <array>
#include <cmath>

#include "plv/estimator/imu_propagator.hpp"
#include "plv/estimator/point_tracks.hpp"
#include "plv/init/dynamic_init.hpp"

namespace plv::init::detail {

using DI = DynamicInitializer;
inline constexpr int kParams = 12;  ///< refinement parameters [dth (left, G), v, b_g, b_a] at the first frame
using Mat12 = Mat<kParams, kParams>;
using Vec12 = Vec<kParams>;
using CandidateStore = TrackStore<PointTrack<DI::kMaxFrames>, DI::kMaxCandidates>;

/// One step of the window's IMU integration: an IMU sample interval, cut at the frame times. The readings
/// at its ends (interpolated where a frame cuts it) and the rotation increment for the bias b_g of
/// WindowSteps (so the steps serve every integration of the window with that b_g, docs/init.md).
struct WindowStep {
  TimeNs t_end_ns = 0;
  double dt = 0.0;
  int interval = 0;  ///< frame interval: frames interval to interval + 1
  int frame = -1;    ///< the frame at the step's end, or -1
  Vec3 gyro_start = Vec3::Zero(), gyro_end = Vec3::Zero(), accel_start = Vec3::Zero(), accel_end = Vec3::Zero();
  ImuIncrement inc;  ///< imu_increment(mean gyro - b_g, dt); identity when dt <= 0
};
inline constexpr int kMaxWindowSteps = DI::kImuCapacity + DI::kMaxFrames;  ///< samples - 1 + frames - 1 at most
struct WindowSteps {
  bool valid = false;  ///< false: to be rebuilt (new window)
  Vec3 b_g = Vec3::Zero();
  int n = 0;
  std::array<WindowStep, kMaxWindowSteps> step{};
};

/// A track used in the solve: its views are the set bits of store[index].slot_mask (frame indices).
struct WindowTrack {
  int index = 0;  ///< into the candidate store
  int views = 0;  ///< views inside the window
  int first = 0, last = 0;
  bool active = true;       ///< false once rejected (behind a camera, outlier)
  Vec3 p_f = Vec3::Zero();  ///< linear step: in the first IMU frame I0; refinement: in G
};

}  // namespace plv::init::detail

namespace plv::init {

struct DynamicInitWorkspace {
  using WindowTrack = detail::WindowTrack;
  using CandidateStore = detail::CandidateStore;
  static constexpr int kParams = detail::kParams;
  using DI = detail::DI;
  // The window: frame times and a contiguous copy of the IMU samples covering it.
  int nf = 0;
  std::array<TimeNs, DI::kMaxFrames> t_ns{};
  int nimu = 0;
  std::array<ImuSample, DI::kImuCapacity> imu{};
  CandidateStore store;
  int ntr = 0;
  std::array<WindowTrack, DI::kMaxTracks> tr{};
  std::array<int, DI::kMaxCandidates> order{};
  std::array<double, DI::kMaxCandidates> scratch{};

  // States at the frames, the camera poses and their Jacobians w.r.t. the parameters.
  std::array<ImuState, DI::kMaxFrames> xs{}, xs_pert{};
  std::array<CameraClone, DI::kMaxFrames> cam{};
  std::array<Mat<6, kParams>, DI::kMaxFrames> J_cam{};
  std::array<std::array<Mat3, DI::kMaxFrames>, 7> rot{};  ///< gyro rotations R_I0_Ik: nominal, +-3 axes
  detail::WindowSteps steps;  ///< integration steps and rotation increments (prepare_window_steps)

  // Per-track Schur blocks (linear step uses the first 6 columns of B).
  std::array<Mat3, DI::kMaxTracks> A_inv{};
  std::array<Mat<3, kParams>, DI::kMaxTracks> B{};
  std::array<Vec3, DI::kMaxTracks> bf{};
  std::array<Vec3, DI::kMaxTracks> p_f_trial{};
  std::array<Mat<kParams, 6>, DI::kMaxFrames> L{};  ///< reduced gradient per unit pose error of frame k
  // Rotation-only hypothesis: per track the first view's (x, y) and inverse depth, and the gate's verdict.
  std::array<Vec3, DI::kMaxTracks> rot_only_d{};
  std::array<bool, DI::kMaxTracks> rot_only_in{};
};

}  // namespace plv::init

namespace plv::init::detail {

/// Linearly interpolated sample at t (a.t_ns <= t <= b.t_ns).
ImuSample interpolate(const ImuSample& a, const ImuSample& b, TimeNs t);

/// Integrate the IMU from the state at the first frame through the window (the propagator's closed-form
/// mean, interval-averaged samples). out[k] is the state at frame k. False if the samples do not cover it.
/// An offset added to the readings of one frame interval (interval m: frames m to m + 1), for the IMU
/// noise's effect on the solution.
struct ReadingOffset {
  int interval = -1;
  Vec3 d_gyro = Vec3::Zero(), d_accel = Vec3::Zero();
};
/// Through ws.steps when they are valid for x_first.b_g (bitwise): the increments are reused unless the
/// offset moves a step's gyro reading; otherwise integrate_window_full. The same bits either way.
bool integrate_window(const DynamicInitWorkspace& ws, const ImuState& x_first, const Vec3& gravity_in_G, ImuState* out,
                      const ReadingOffset& offset = {});
/// The integration step by step from the samples (every rotation increment computed).
bool integrate_window_full(const DynamicInitWorkspace& ws, const ImuState& x_first, const Vec3& gravity_in_G,
                           ImuState* out, const ReadingOffset& offset = {});

/// The window's integration steps with their rotation increments for b_g, into ws.steps: kept if they are
/// valid for this b_g (bitwise), else rebuilt. ws.steps.valid = false when the window changes
/// (try_initialize, refine). False (and ws.steps invalid) if the samples do not cover the window.
bool prepare_window_steps(DynamicInitWorkspace& ws, const Vec3& b_g);

/// Camera pose of IMU state x (the IMU-to-camera extrinsics T).
CameraClone camera_of(const ImuState& x, const Extrinsics& T);

/// The window integrated from x_first (ws.xs), its cameras (ws.cam) and each camera's standard-form pose error
/// Jacobian w.r.t. the parameters (ws.J_cam, 6 x kParams): R_G_I0 and v0 in closed form, b_g and b_a by central
/// differences of the integration. False if the samples do not cover the window.
bool camera_jacobians(DynamicInitWorkspace& ws, const Vec3& gravity_in_G, const Extrinsics& T_I_C,
                      const ImuState& x_first);

/// The IMU white noise's share of P0 (docs/init.md, "Covariance"): the refinement treats the IMU as exact, so
/// the readings' noise moves the solution by -Sigma G H_u n and the newest state by -J_u n besides. With the
/// refinement's final linearization in ws, Sigma its inverse information and J[f] the parameter-to-error
/// Jacobian of the newest state in form f (0 invariant, 1 standard), adds (J Sigma G H_u - J_u) Q (.)^T to P[f].
void add_imu_noise_covariance(DynamicInitWorkspace& ws, const FilterConfig& filter, const ImuState& x_first,
                              const Mat12& Sigma, const Mat<15, kParams>* J, Mat<15, 15>* P);

/// Gyro-only rotations R_I0_Ik with bias b_g.
bool gyro_rotations(const DynamicInitWorkspace& ws, const Vec3& b_g, Mat3* R_out);

struct RotationOnlyInput {
  Vec3 b_g_prior = Vec3::Zero();
  double sigma_b_g_prior = 0.1;
  double sigma_norm = 1.0;               ///< pixel sigma on the normalised plane
  double max_inverse_depth = 2.0;        ///< depths under 0.5 m are not trusted (as the linear step's) [1/m]
  double track_gate_probability = 0.99;  ///< per-track chi-square gate
  double residual_probability = 0.999;   ///< the window's chi-square bound
  double max_outlier_fraction = 0.3;     ///< more gated tracks: the model does not fit
};
struct ParallaxResult {
  bool rotation_explains = false;  ///< the rotation-only model fits the window to the pixel noise
  double rotation_only_chi2 = 0.0, rotation_only_chi2_bound = 0.0;
  int rotation_only_dof = 0, rotation_only_tracks = 0, rotation_only_outliers = 0;
  double compensated_rad = 0.0, raw_parallax_rad = 0.0, rotation_rad = 0.0;
  Vec3 b_g_rotation_only = Vec3::Zero();
  bool ok = false;
};
/// The rotation-only hypothesis (the IMU rotates in place: the camera moves on the lever arm only): gyro
/// bias (with its prior) and per track a direction and inverse depth fitted to every view by Gauss-Newton,
/// per-track chi-square gate, and the window's chi-square against its quantile. Also the median raw
/// parallax (first to last view) and the median angle the fitted rotation leaves (diagnostic).
ParallaxResult measure_parallax(DynamicInitWorkspace& ws, const Extrinsics& T_I_C, const RotationOnlyInput& in);

struct TriangulationResult {
  double parallax_rad = 0.0;          ///< median angle at the feature between its first and last view's rays
  double depth_rel_sigma = HUGE_VAL;  ///< median relative sigma of the depth along the newest view's ray
};
/// The refined solution's triangulation over the active tracks (tr[i].p_f in G, ws.xs the window's states in
/// G): per track the information of its views about the point with the poses held, and from it the sigma of
/// the depth along the newest view's ray relative to the depth (every view, not a two-view approximation).
TriangulationResult triangulation_precision(DynamicInitWorkspace& ws, const Extrinsics& T_I_C, double sigma_norm);

struct ExcitationResult {
  double rms_m_s2 = 0.0, chi2 = 0.0, chi2_bound = 0.0;
  bool excited = false, ok = false;
};
/// Frame-averaged specific force in the first IMU frame, detrended (quadratic in time), against its
/// noise: a chi-square test of "gravity + noise only".
ExcitationResult measure_excitation(const DynamicInitWorkspace& ws, const Vec3& b_g, const ImuNoise& noise,
                                    double gravity_m_s2, double probability);

struct LinearResult {
  bool ok = false;
  Vec3 g_in_I0 = Vec3::Zero(), v_in_I0 = Vec3::Zero();
  double gravity_norm_unconstrained = 0.0, condition = 0.0;
};
/// Closed-form visual-inertial alignment in I0 (features into tr[i].p_f, in I0); tracks behind a camera
/// are deactivated.
LinearResult linear_alignment(DynamicInitWorkspace& ws, const Extrinsics& T_I_C, const Vec3& b_g, double gravity_m_s2);

/// Heading of body axis j of R_G_I (the yaw gauge) and its derivative w.r.t. a left perturbation.
double heading(const Mat3& R_G_I, int axis);
Vec3 heading_jacobian(const Mat3& R_G_I, int axis);

struct RefineInput {
  const FilterConfig* filter = nullptr;
  const DynamicInitConfig* cfg = nullptr;
  int yaw_axis = 0;
};
struct RefineResult {
  bool ok = false;
  /// Stopped after a gating round: more than max_outlier_fraction of the tracks it began with are
  /// outliers, which refuses the window whatever later rounds would give (chi2 and information unset).
  bool too_many_outliers = false;
  int iterations = 0, outliers = 0, tracks = 0, observations = 0;
  double chi2 = 0.0;
  Mat12 information = Mat12::Zero();  ///< reduced (features eliminated), priors included
};
/// Gauss-Newton / Levenberg-Marquardt over the window; x_first (R, v, b_g, b_a at the first frame, p = 0)
/// and the features (tr[i].p_f, in G) are refined in place.
RefineResult refine(DynamicInitWorkspace& ws, const RefineInput& in, ImuState& x_first);

/// x_first moved by the parameter step d: R <- Exp(d_th) R, v, b_g, b_a additive.
ImuState perturb(const ImuState& x_first, const Vec12& d);

}  // namespace plv::init::detail
