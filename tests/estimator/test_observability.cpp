// Observability (paper section VI, eqs. 15-18 and 30), numerically, with the code's own Jacobians:
// point_residual / line_residual / vp_residual (clone Jacobians mapped to the IMU state) and the
// propagator's Phi. State for the analysis (EKF-SLAM style, features as states):
//   [IMU 15: th v p b_g b_a | points 3 each, additive error f | lines 4 each, global error (dpsi, dphi)]
// O = [H_1; H_2 Phi(2,1); ...; H_K Phi(K,1)] (eq. 15) over 2 s, camera at 10 Hz, IMU at 200 Hz.
// The IMU/clone linearisation point is re-drawn at every camera time (truth (+) 0.01 rad, 3 cm/s,
// 3 cm, 2e-3 rad/s, 2e-2 m/s^2 random errors, as a filter's updates move it) and Phi(k+1,k) is
// propagated from it; each feature keeps one perturbed linearisation point (5 cm; 0.01 rad/0.01),
// as in the MSCKF, where a track is linearised once at its triangulated estimate (Proposition 1).
//
// Camera of IMU state (docs/estimator.md): th_C = th; p_C = p (invariant), p - [R p_C_in_I]x th
// (standard). Analytic null space N (columns: translation t = e_x, e_y, e_z; yaw about g^):
//   right-invariant (eq. 5):   th = g^, v = p = b = 0           | t: p = t, v = th = b = 0
//   standard:                  th = g^, v = g^ x v1, p = g^ x p1 | t: same as above
//   point (additive, both):    f = g^ x p_f                      | f = t
//   line (global error eq. 31, unit Plucker n = cos(phi) u1, d = sin(phi) u2, u3 = u1 x u2):
//                              dpsi = g^, dphi = 0               | dpsi = -tan(phi) (u1.t) u2,
//                                                                  dphi = sin^2(phi) (u3.t)
// (a rotation of the world rotates U, a translation gives n <- n + t x d). In the invariant form the
// IMU part of N is state independent, the (th, v, p) block of Phi is too, and N has no bias part, so
// O N = 0 at any IMU estimate. In the standard form N depends on (v, p), and Phi(k+1,k) N(x^_k) =
// N(x^_{k+1}) only if x^_{k+1} is the propagated x^_k: a filter's updates break this (spurious yaw).
// With the invariant landmark error of eq. 5 (anchored at the current IMU rotation, eq. 12), the
// point part of N is f = 0 for yaw, the point rows gain point_anchor_rotation_jacobian() on th, and
// Phi gains the point rows [p_f]x (Phi_th,: - [I 0]) (chain rule of xi_f = f + [p_f]x th); then
// points may be re-linearised at every step too (checked; with the additive f they may not, since
// the yaw column g^ x p_f moves with p_f). Lines cannot: a translation along d does not move a line,
// so the translation column of any 4-dof line error depends on the line estimate (checked: a line
// re-linearised at every step makes translation "observable").
// VP (eqs. 17-18): VP rows see only th and the line direction; N_v (11 columns for one line: world
// rotation th = dpsi = I, v, p, dpsi = d, dphi = |d|) satisfies O_v N_v = 0.
// Eq. 30: at one step k, the line's own block of O_lk (2x4) has a 2-dim null space N_ok; the paper
// states O_vk N_lk != 0 with N_lk = [0; N_ok]. Numerically O_vk N_lk has rank 1: the VP observes the
// line direction within its interpretation plane; the other N_ok direction, a parallel shift of the
// line in that plane (its depth), is invisible to a VP and is observed by the other views' parallax.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cstdio>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "plv/estimator/imu_propagator.hpp"
#include "plv/estimator/line_model.hpp"
#include "plv/estimator/point_model.hpp"
#include "plv/estimator/vp_model.hpp"

namespace plv {
namespace {

using Eigen::MatrixXd;

constexpr int kImuPerCam = 20;  // 200 Hz IMU, 10 Hz camera
constexpr int kFrames = 21;     // 2 s
constexpr double kDt = 0.005;
constexpr double kNullTol = 1e-9;  // relative singular value below which a direction is unobservable
constexpr double kMinGap = 1e6;    // required ratio smallest observable / largest unobservable

struct Segment {
  Vec3 a, b;
};

// A smooth 3D trajectory (all three rotation axes and accelerations excited), a camera looking along
// body x, 8 points 5-9 m ahead and 2 receding lines (their VPs are in the image).
struct Scenario {
  Vec3 g = Vec3(0, 0, -9.81);
  Extrinsics T_I_C;
  std::vector<ImuSample> imu;
  std::vector<ImuState> truth;  // at the camera times
  std::vector<Vec3> points;
  std::vector<Segment> segments;

  Scenario() {
    T_I_C.R_I_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_I_C.p_C_in_I = Vec3(0.05, -0.02, 0.01);
    const Vec3 Ar(0.15, 0.12, 0.3), wr(1.3, 1.7, 0.9), cr(0.0, 0.5, 0.0);
    const Vec3 Ap(0.2, 0.4, 0.15), wp(1.1, 1.5, 2.1), cp(0.0, 0.3, 0.0);
    const Vec3 v0(0.8, 0, 0);
    for (int i = 0; i <= kImuPerCam * (kFrames - 1); ++i) {
      const double t = i * kDt;
      Vec3 phi, dphi, acc;
      for (int j = 0; j < 3; ++j) {
        phi(j) = Ar(j) * std::sin(wr(j) * t + cr(j));
        dphi(j) = Ar(j) * wr(j) * std::cos(wr(j) * t + cr(j));
        acc(j) = -Ap(j) * wp(j) * wp(j) * std::sin(wp(j) * t + cp(j));
      }
      if (i == 0) {  // initial state of the analytic motion; the truth is its exact dead reckoning
        ImuState x;
        x.R_G_I = so3::Exp(phi);
        for (int j = 0; j < 3; ++j) {
          x.p_I_in_G(j) = Ap(j) * std::sin(cp(j));
          x.v_I_in_G(j) = v0(j) + Ap(j) * wp(j) * std::cos(cp(j));
        }
        truth.push_back(x);
      }
      ImuSample s;
      s.gyro_rad_s = so3::Jr(phi) * dphi;  // R = Exp(phi): dR/dt = R [J_r(phi) dphi]x
      s.accel_m_s2 = so3::Exp(phi).transpose() * (acc - g);
      imu.push_back(s);
    }
    ImuState x = truth[0];
    for (int k = 1; k < kFrames; ++k) truth.push_back(x = propagate(ErrorForm::kStandard, x, k - 1, nullptr));
    for (int i = 0; i < 8; ++i) {
      points.emplace_back(5.0 + 0.5 * i, 3.0 * std::cos(1.7 * i), 1.4 * std::sin(2.3 * i + 0.4));
    }
    segments.push_back({Vec3(4.0, 2.5, -1.0), Vec3(8.0, 3.1, -0.8)});
    segments.push_back({Vec3(5.0, -2.0, 1.2), Vec3(9.0, -2.8, 0.8)});
  }

  // Propagate x over the IMU samples of frame interval k -> k+1; accumulates Phi (15x15) if given.
  ImuState propagate(ErrorForm form, ImuState x, int k, Mat15* Phi) const {
    if (Phi != nullptr) Phi->setIdentity();
    for (int i = k * kImuPerCam; i < (k + 1) * kImuPerCam; ++i) {
      Mat15 P, Qd;
      propagate_imu_interval(form, ImuNoise{}, g, 0.5 * (imu[i].gyro_rad_s + imu[i + 1].gyro_rad_s),
                             0.5 * (imu[i].accel_m_s2 + imu[i + 1].accel_m_s2), kDt, x, P, Qd);
      if (Phi != nullptr) *Phi = (P * *Phi).eval();
    }
    return x;
  }

  CameraClone camera(const ImuState& x) const {
    return CameraClone{0, x.R_G_I * T_I_C.R_I_C, x.p_I_in_G + x.R_G_I * T_I_C.p_C_in_I};
  }
  int dim() const { return 15 + 3 * static_cast<int>(points.size()) + 4 * static_cast<int>(segments.size()); }
  int pt(int j) const { return 15 + 3 * j; }
  int ln(int j) const { return 15 + 3 * static_cast<int>(points.size()) + 4 * j; }
};

enum class Break { kNone, kPointThetaSign, kLinePhiSign };

struct Options {
  bool perturb = true;             // false: linearise at the truth
  bool lines = true, vps = false;  // measurement sets besides the points
  bool invariant_points = false;   // eq. 5 landmark error, points re-linearised at every step
  bool relinearise_lines = false;  // lines re-linearised at every step (the MSCKF does not)
  int break_step = -1;             // mutation at this step only (-1: at every step)
  Break mutation = Break::kNone;
  unsigned seed = 1;
};

struct Result {
  MatrixXd O;
  ImuState x1;               // IMU linearisation point at t_1
  std::vector<Vec3> points;  // feature linearisation points
  std::vector<OrthonormalLine> lines;
  std::vector<int> line_rows, vp_rows, kind;  // per block of 2 rows: kind 0 point, 1 line, 2 VP
};

Vec3 randn3(std::mt19937_64& rng, double s) {
  std::normal_distribution<double> n(0.0, 1.0);  // (sigma 0 is not a valid distribution parameter)
  const double a = n(rng), b = n(rng), c = n(rng);
  return s * Vec3(a, b, c);
}

OrthonormalLine perturbed_line(const Segment& seg, std::mt19937_64& rng, double s) {
  const Vec3 dpsi = randn3(rng, 0.01 * s);
  const Vec4 d(dpsi.x(), dpsi.y(), dpsi.z(), randn3(rng, 0.01 * s).x());
  return retract_line(LineErrorForm::kGlobal, to_orthonormal(line_from_points(seg.a, seg.b)), d);
}

Result build(const Scenario& sc, ErrorForm form, const Options& opt) {
  std::mt19937_64 rng(opt.seed);
  const int n = sc.dim(), P = static_cast<int>(sc.points.size()), L = static_cast<int>(sc.segments.size());
  const double s = opt.perturb ? 1.0 : 0.0;
  Result res;
  for (const Vec3& p : sc.points) res.points.push_back(p + randn3(rng, 0.05 * s));
  for (const Segment& seg : sc.segments) res.lines.push_back(perturbed_line(seg, rng, s));
  std::vector<MatrixXd> rows;
  MatrixXd Phi = MatrixXd::Identity(n, n);  // Phi(t_k, t_1)
  for (int k = 0; k < kFrames; ++k) {
    ImuState x = sc.truth[k];  // linearisation point at t_k
    Vec<15> e;
    const double sig[5] = {0.01, 0.03, 0.03, 2e-3, 2e-2};  // th, v, p, b_g, b_a
    for (int b = 0; b < 5; ++b) {
      const Vec3 eb = randn3(rng, sig[b] * s);
      e.segment<3>(3 * b) = eb;
    }
    retract_imu(form, e, x);
    if (k == 0) res.x1 = x;
    if (opt.relinearise_lines && k > 0) {
      for (int j = 0; j < L; ++j) res.lines[j] = perturbed_line(sc.segments[j], rng, s);
    }
    if (opt.invariant_points && k > 0) {
      for (int j = 0; j < P; ++j) res.points[j] = sc.points[j] + randn3(rng, 0.05 * s);
    }
    const CameraClone C = sc.camera(x), Ct = sc.camera(sc.truth[k]);
    Mat<6, 15> Jc = Mat<6, 15>::Zero();  // clone error from IMU error
    Jc.block<3, 3>(0, idx::kTh).setIdentity();
    Jc.block<3, 3>(3, idx::kPos).setIdentity();
    if (form == ErrorForm::kStandard) Jc.block<3, 3>(3, idx::kTh) = -so3::hat(x.R_G_I * sc.T_I_C.p_C_in_I);
    // Hf stays fixed-size (a conversion to MatrixXd trips GCC 12's -Warray-bounds under AVX-512).
    auto add = [&](const Mat<2, 6>& Hc, int col, const auto& Hf, int kind) {
      constexpr int kCols = std::decay_t<decltype(Hf)>::ColsAtCompileTime;
      MatrixXd H = MatrixXd::Zero(2, n);
      const Mat<2, 15> HcJ = Hc * Jc;
      H.template block<2, 15>(0, 0) = HcJ;
      H.template block<2, kCols>(0, col) = Hf;
      if (kind == 0 && opt.invariant_points) {
        const Mat<2, 3> Ja = point_anchor_rotation_jacobian(C, res.points[(col - 15) / 3]);
        H.block<2, 3>(0, idx::kTh) += Ja;
      }
      rows.push_back(H * Phi);
      res.kind.push_back(kind);
    };
    const bool broken = opt.break_step < 0 || opt.break_step == k;
    Vec2 r;
    Mat<2, 6> Hc = Mat<2, 6>::Zero();
    for (int j = 0; j < P; ++j) {
      Mat<2, 3> Hf = Mat<2, 3>::Zero();
      const Vec3 pc = Ct.R_G_C.transpose() * (sc.points[j] - Ct.p_C_in_G);
      EXPECT_TRUE(point_residual(form, C, res.points[j], pc.head<2>() / pc.z(), r, &Hc, &Hf));
      if (opt.mutation == Break::kPointThetaSign && j == 0 && broken) Hc.leftCols<3>() *= -1.0;
      add(Hc, sc.pt(j), Hf, 0);
    }
    for (int j = 0; j < L && opt.lines; ++j) {
      Mat<2, 4> Hl = Mat<2, 4>::Zero();
      const Vec3 a = Ct.R_G_C.transpose() * (sc.segments[j].a - Ct.p_C_in_G);
      const Vec3 b = Ct.R_G_C.transpose() * (sc.segments[j].b - Ct.p_C_in_G);
      EXPECT_TRUE(line_residual(form, LineErrorForm::kGlobal, C, res.lines[j], a.head<2>() / a.z(), b.head<2>() / b.z(),
                                r, &Hc, &Hl));
      if (opt.mutation == Break::kLinePhiSign && j == 0 && broken) Hl.col(3) *= -1.0;
      if (j == 0) res.line_rows.push_back(2 * static_cast<int>(rows.size()));
      add(Hc, sc.ln(j), Hl, 1);
      if (!opt.vps) continue;
      Vec3 dC = Ct.R_G_C.transpose() * (sc.segments[j].b - sc.segments[j].a);
      dC *= dC.z() < 0.0 ? -1.0 : 1.0;
      EXPECT_TRUE(vp_residual(LineErrorForm::kGlobal, C, res.lines[j], dC.head<2>() / dC.z(), r, &Hc, &Hl));
      if (j == 0) res.vp_rows.push_back(2 * static_cast<int>(rows.size()));
      add(Hc, sc.ln(j), Hl, 2);
    }
    if (k + 1 == kFrames) break;
    Mat15 Phi_imu;
    sc.propagate(form, x, k, &Phi_imu);  // Phi(t_k+1, t_k) from this step's linearisation point
    MatrixXd step = MatrixXd::Identity(n, n);
    step.topLeftCorner(15, 15) = Phi_imu;
    for (int j = 0; j < P && opt.invariant_points; ++j) {
      step.block(sc.pt(j), 0, 3, 15) = so3::hat(res.points[j]) * Phi_imu.topRows<3>();
      step.block(sc.pt(j), 0, 3, 3) -= so3::hat(res.points[j]);
    }
    Phi = (step * Phi).eval();
  }
  res.O.resize(2 * static_cast<int>(rows.size()), n);
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) res.O.middleRows(2 * i, 2) = rows[i];
  return res;
}

// The analytic null space (see the header): 3 translation columns and the yaw column.
MatrixXd analytic_null_space(const Scenario& sc, ErrorForm form, const Result& lin, bool invariant_points) {
  MatrixXd N = MatrixXd::Zero(sc.dim(), 4);
  const Vec3 gh = -sc.g.normalized();
  N.block<3, 3>(idx::kPos, 0).setIdentity();
  N.block<3, 1>(idx::kTh, 3) = gh;
  if (form == ErrorForm::kStandard) {
    N.block<3, 1>(idx::kVel, 3) = gh.cross(lin.x1.v_I_in_G);
    N.block<3, 1>(idx::kPos, 3) = gh.cross(lin.x1.p_I_in_G);
  }
  for (int j = 0; j < static_cast<int>(lin.points.size()); ++j) {
    N.block<3, 3>(sc.pt(j), 0).setIdentity();
    if (!invariant_points) N.block<3, 1>(sc.pt(j), 3) = gh.cross(lin.points[j]);
  }
  for (int j = 0; j < static_cast<int>(lin.lines.size()); ++j) {
    const OrthonormalLine& o = lin.lines[j];
    N.block<3, 3>(sc.ln(j), 0) = -std::tan(o.phi) * o.U.col(1) * o.U.col(0).transpose();
    N.block<1, 3>(sc.ln(j) + 3, 0) = std::pow(std::sin(o.phi), 2) * o.U.col(2).transpose();
    N.block<3, 1>(sc.ln(j), 3) = gh;
  }
  return N;
}

struct NullSpace {
  int dim = 0;
  double gap = 0.0;  // smallest observable / largest unobservable singular value
};

NullSpace null_space(const MatrixXd& O, const char* what) {
  const Eigen::VectorXd sv = Eigen::JacobiSVD<MatrixXd>(O).singularValues();
  const int n = static_cast<int>(sv.size());
  NullSpace ns;
  while (ns.dim < n && sv(n - 1 - ns.dim) < kNullTol * sv(0)) ++ns.dim;
  ns.gap = sv(n - 1 - ns.dim) / std::max(sv(n - ns.dim), 1e-300);
  std::printf("%-50s null dim %d, gap %.1e, smallest rel. singular values:", what, ns.dim, ns.gap);
  for (int i = std::max(0, n - ns.dim - 3); i < n; ++i) std::printf(" %.1e", sv(i) / sv(0));
  std::printf("\n");
  return ns;
}

// max over columns of |O n_i| / (|O|_2 |n_i|)
double relative_residual(const MatrixXd& O, const MatrixXd& N) {
  const double o = Eigen::JacobiSVD<MatrixXd>(O).singularValues()(0);
  double m = 0.0;
  for (int i = 0; i < N.cols(); ++i) m = std::max(m, (O * N.col(i)).norm() / (o * N.col(i).norm()));
  return m;
}

TEST(Observability, RightInvariantKeepsTheFourDimNullSpaceAtPerturbedEstimates) {
  const Scenario sc;
  for (const bool inv_points : {false, true}) {
    for (unsigned seed = 0; seed < 4; ++seed) {
      Options opt;
      opt.perturb = seed > 0;  // seed 0: truth linearisation
      opt.seed = seed;
      opt.invariant_points = inv_points;
      const Result lin = build(sc, ErrorForm::kRightInvariant, opt);
      const std::string what = std::string("invariant, ") + (seed > 0 ? "perturbed" : "truth") +
                               (inv_points ? ", eq. 5 points re-linearised" : "");
      const NullSpace ns = null_space(lin.O, what.c_str());
      EXPECT_EQ(ns.dim, 4) << "seed " << seed;
      EXPECT_GT(ns.gap, kMinGap) << "seed " << seed;
      const double rel = relative_residual(lin.O, analytic_null_space(sc, ErrorForm::kRightInvariant, lin, inv_points));
      std::printf("  |O N| / (|O| |N|) = %.1e\n", rel);
      EXPECT_LT(rel, 1e-12) << "seed " << seed;
    }
  }
}

TEST(Observability, StandardFormGainsSpuriousYawInformationAtInconsistentEstimates) {
  const Scenario sc;
  Options opt;
  opt.perturb = false;  // consistent (true) linearisation: the 4-dim null space, N of x_1
  const Result truth = build(sc, ErrorForm::kStandard, opt);
  const NullSpace ns0 = null_space(truth.O, "standard, truth");
  EXPECT_EQ(ns0.dim, 4);
  EXPECT_GT(ns0.gap, kMinGap);
  EXPECT_LT(relative_residual(truth.O, analytic_null_space(sc, ErrorForm::kStandard, truth, false)), 1e-12);
  for (unsigned seed = 1; seed < 4; ++seed) {
    opt.perturb = true;
    opt.seed = seed;
    const Result lin = build(sc, ErrorForm::kStandard, opt);
    const NullSpace ns = null_space(lin.O, "standard, perturbed");
    EXPECT_EQ(ns.dim, 3) << "seed " << seed;
    EXPECT_GT(ns.gap, kMinGap) << "seed " << seed;
    const MatrixXd N = analytic_null_space(sc, ErrorForm::kStandard, lin, false);
    const double rt = relative_residual(lin.O, N.leftCols(3)), ry = relative_residual(lin.O, N.rightCols(1));
    std::printf("  translation |O N| rel %.1e, yaw |O N| rel %.1e\n", rt, ry);
    EXPECT_LT(rt, 1e-12);  // translation stays unobservable ...
    EXPECT_GT(ry, 1e-5);   // ... yaw does not
  }
}

TEST(Observability, VanishingPointsKeepTheNullSpaceAndObserveTheLineDirection) {
  const Scenario sc;
  Options opt;
  opt.vps = true;
  for (unsigned seed = 1; seed < 4; ++seed) {
    opt.seed = seed;
    const Result lin = build(sc, ErrorForm::kRightInvariant, opt);
    const NullSpace ns = null_space(lin.O, "invariant, points + lines + VPs, perturbed");
    EXPECT_EQ(ns.dim, 4);
    EXPECT_GT(ns.gap, kMinGap);
    EXPECT_LT(relative_residual(lin.O, analytic_null_space(sc, ErrorForm::kRightInvariant, lin, false)), 1e-12);

    ASSERT_EQ(lin.vp_rows.size(), static_cast<size_t>(kFrames));
    // Eq. 18: the VP rows alone, O_v, annihilate N_v (world rotation, v, p, and per line dpsi = d,
    // dphi = |d|): 9 + 2 L directions, 11 for one line.
    std::vector<int> vp;
    for (int i = 0; i < static_cast<int>(lin.kind.size()); ++i) {
      if (lin.kind[i] == 2) vp.push_back(i);
    }
    MatrixXd Ov(2 * static_cast<int>(vp.size()), sc.dim());
    for (int i = 0; i < static_cast<int>(vp.size()); ++i) Ov.middleRows(2 * i, 2) = lin.O.middleRows(2 * vp[i], 2);
    const int L = static_cast<int>(lin.lines.size());
    MatrixXd Nv = MatrixXd::Zero(sc.dim(), 9 + 2 * L);
    Nv.topLeftCorner(9, 9).setIdentity();
    for (int j = 0; j < L; ++j) {
      const PluckerLine Lp = to_plucker(lin.lines[j]);
      Nv.block<3, 3>(sc.ln(j), 0).setIdentity();
      Nv.block<3, 1>(sc.ln(j), 9 + j) = Lp.d;
      Nv(sc.ln(j) + 3, 9 + L + j) = Lp.d.norm();
    }
    const double rv = relative_residual(Ov, Nv);
    std::printf("  eq. 18: |O_v N_v| rel %.1e (%d columns)\n", rv, static_cast<int>(Nv.cols()));
    EXPECT_LT(rv, 1e-12);

    // Eq. 30, at every step k: N_ok = null space of line 0's own 2x4 block of O_lk; then
    // O_lk N_lk = 0 and O_vk N_lk != 0 (rank 1: the direction in the interpretation plane).
    double min_s1 = 1e300, max_s2 = 0.0;
    for (int k = 0; k < kFrames; ++k) {
      const MatrixXd Olk = lin.O.middleRows(lin.line_rows[k], 2), Ovk = lin.O.middleRows(lin.vp_rows[k], 2);
      Eigen::JacobiSVD<MatrixXd> svd(Olk.middleCols(sc.ln(0), 4), Eigen::ComputeFullV);
      ASSERT_GT(svd.singularValues()(1), 1e-3 * svd.singularValues()(0));  // rank 2: 2-dim N_ok
      MatrixXd Nl = MatrixXd::Zero(sc.dim(), 2);
      Nl.middleRows(sc.ln(0), 4) = svd.matrixV().rightCols(2);
      EXPECT_LT((Olk * Nl).norm(), 1e-12 * Olk.norm());
      const Eigen::Vector2d s = Eigen::JacobiSVD<MatrixXd>(Ovk * Nl).singularValues() / Ovk.norm();
      min_s1 = std::min(min_s1, s(0));
      max_s2 = std::max(max_s2, s(1));
    }
    std::printf("  eq. 30: sv(O_vk N_lk)/|O_vk| over k: largest >= %.1e, second <= %.1e\n", min_s1, max_s2);
    EXPECT_GT(min_s1, 1e-2);   // O_vk N_lk != 0 ...
    EXPECT_LT(max_s2, 1e-12);  // ... in one direction only: the line's depth needs parallax
  }
  // Lines re-linearised at every step: no 4-dof line error has a state-independent translation
  // direction (a shift along d does not move the line), so translation becomes "observable". The
  // null space above relies on one linearisation point per line track, as the MSCKF has.
  opt.relinearise_lines = true;
  const Result relin = build(sc, ErrorForm::kRightInvariant, opt);
  const NullSpace ns = null_space(relin.O, "invariant, lines re-linearised each step");
  EXPECT_EQ(ns.dim, 1);  // yaw only
  EXPECT_GT(ns.gap, kMinGap);
  EXPECT_GT(relative_residual(relin.O, analytic_null_space(sc, ErrorForm::kRightInvariant, relin, false).leftCols(3)),
            1e-5);
}

// Sanity: one wrong Jacobian sign (point 0's H_th, or line 0's dphi column) at one step k = 10
// shrinks the null space and gives O N != 0. The same error at every step is absorbed by the free
// feature state (the null dimension stays 4, the null space moves): only O N != 0 detects it.
TEST(Observability, ABrokenJacobianIsDetected) {
  const Scenario sc;
  for (const Break b : {Break::kPointThetaSign, Break::kLinePhiSign}) {
    for (const int step : {10, -1}) {
      Options opt;
      opt.mutation = b;
      opt.break_step = step;
      const Result lin = build(sc, ErrorForm::kRightInvariant, opt);
      const NullSpace ns = null_space(lin.O, b == Break::kPointThetaSign ? "invariant, point H_th sign flipped"
                                                                         : "invariant, line H_phi sign flipped");
      EXPECT_EQ(ns.dim, step < 0 ? 4 : 3);
      EXPECT_GT(ns.gap, kMinGap);
      const double rel = relative_residual(lin.O, analytic_null_space(sc, ErrorForm::kRightInvariant, lin, false));
      std::printf("  (step %d) |O N| / (|O| |N|) = %.1e\n", step, rel);
      EXPECT_GT(rel, 1e-4);
    }
  }
}

}  // namespace
}  // namespace plv
