// The point update's per-track accumulation equals the explicit Householder null-space projection
// of the stacked rows, in both error forms; the gate rejects an outlier track; the compression of a
// frame's tracks equals a Householder QR of all their projected rows, and its EKF update the update
// with every row.
// GCC 12 at -O3 reports "iteration 2305843009213693951 invokes undefined behavior" inside Eigen's
// row-major matrix-vector product (BlasUtil.h) once this file's fixed sizes are propagated into it: a
// false positive of -Waggressive-loop-optimizations (the loop runs to the matrix's column count).
#if defined(__GNUC__) && !defined(__clang__)  // a GCC warning (host-debug builds with Clang)
#pragma GCC diagnostic ignored "-Waggressive-loop-optimizations"
#endif

#include <gtest/gtest.h>

#include <random>

#include "common/ref_math.hpp"  // the dense decompositions, compiled once in plv_test_math
#include "householder_reference.hpp"
#include "msckf_update_8.hpp"  // MsckfUpdate<8, 63>, compiled once in plv_test_update8

namespace plv {
namespace {

constexpr int N = test::kUpdateWindow;
constexpr int kDim = test::kUpdateDim;

struct TrackSetup {
  std::array<CameraClone, N> clones;
  PointTrack<N> track;
  linalg::Buffer<kDim, kDim> P;
  FilterConfig cfg;
  Vec3 p_f = Vec3(0.5, -0.3, 7.0);

  explicit TrackSetup(ErrorForm form) {
    cfg.error_form = form;
    std::mt19937_64 rng(5);
    for (int s = 0; s < N; ++s) {
      clones[s].R_G_C = so3::Exp(Vec3(0.01 * s, 0.02 * s, -0.01 * s));
      clones[s].p_C_in_G = Vec3(0.15 * s, 0.01 * s, 0.05 * s);
    }
    track = make_track(p_f, 1, rng);
    Eigen::MatrixXd J = Eigen::MatrixXd::Random(kDim, kDim);
    P.m() = 1e-6 * J * J.transpose() + 1e-6 * Eigen::MatrixXd::Identity(kDim, kDim);
  }

  /// Track `id` of the point p_f seen from slots 1..N-1 (slot 0 unused) with pixel noise.
  PointTrack<N> make_track(const Vec3& p, std::uint64_t id, std::mt19937_64& rng) const {
    std::normal_distribution<double> n;
    PointTrack<N> t;
    t.id = id;
    for (int s = 1; s < N; s += 1) {
      const Vec3 pc = clones[s].R_G_C.transpose() * (p - clones[s].p_C_in_G);
      t.obs[s] = pc.head<2>() / pc.z() + cfg.pixel_sigma_norm * Vec2(n(rng), n(rng));
      t.slot_mask |= std::uint64_t{1} << s;
    }
    return t;
  }
};

/// The projected rows H_o, r_o of a reference.
struct ProjectedRows {
  Eigen::MatrixXd Ho;
  Eigen::VectorXd ro;
  bool ok = false;
};

/// Reference: triangulate the same way, stack the rows, project with Householder reflections. (A
/// failed ASSERT returns early with ok == false.)
void reference_rows(const TrackSetup& su, const PointTrack<N>& track, ErrorForm form, ProjectedRows& ref) {
  std::vector<TriangulationView> views;
  std::vector<int> slots;
  for (int s = 0; s < N; ++s)
    if ((track.slot_mask >> s) & 1U) {
      views.push_back(TriangulationView{&su.clones[s], track.obs[s]});
      slots.push_back(s);
    }
  TriangulationOptions opt;
  opt.max_rms_residual = su.cfg.max_reprojection_norm * su.cfg.pixel_sigma_norm;
  Vec3 p;
  ASSERT_EQ(triangulate_point(views.data(), static_cast<int>(views.size()), opt, p), TriangulationStatus::kOk);
  const int n = static_cast<int>(views.size()), m = 2 * n;
  Eigen::MatrixXd Hf(m, 3), Hx = Eigen::MatrixXd::Zero(m, 6 * N);
  Eigen::VectorXd r(m);
  for (int i = 0; i < n; ++i) {
    Vec2 ri;
    Mat<2, 6> Hc;
    Mat<2, 3> Hfi;
    ASSERT_TRUE(point_residual(form, su.clones[slots[i]], p, views[i].uv, ri, &Hc, &Hfi));
    const double w = 1.0 / su.cfg.pixel_sigma_norm;
    r.segment<2>(2 * i) = w * ri;
    Hx.block<2, 6>(2 * i, 6 * slots[i]) = w * Hc;
    Hf.block<2, 3>(2 * i, 0) = w * Hfi;
  }
  ASSERT_TRUE(test::nullspace_project(Hf.data(), Hx.data(), 6 * N, r.data(), m, m));
  ref.Ho = Hx.bottomRows(m - 3);
  ref.ro = r.tail(m - 3);
  ref.ok = true;
}

class UpdateForms : public ::testing::TestWithParam<ErrorForm> {};

TEST_P(UpdateForms, AccumulationEqualsExplicitHouseholderProjection) {
  const ErrorForm form = GetParam();
  TrackSetup su(form);
  auto up = std::make_unique<MsckfUpdate<N, kDim>>(su.cfg);
  linalg::GemmWorkspace ws;
  up->begin();
  const auto res = up->add_track(form, su.track, su.clones, su.P.m(), ws);
  ASSERT_EQ(res.status, (MsckfUpdate<N, kDim>::TrackStatus::kUsed));
  EXPECT_EQ(res.rows, 2 * 7 - 3);

  ProjectedRows ref;
  reference_rows(su, su.track, form, ref);
  ASSERT_TRUE(ref.ok);
  const Eigen::MatrixXd& Ho = ref.Ho;
  const Eigen::VectorXd& ro = ref.ro;
  const Eigen::MatrixXd lam_ref = Ho.transpose() * Ho;
  const Eigen::VectorXd eta_ref = Ho.transpose() * ro;
  EXPECT_LT((Eigen::MatrixXd(up->normal_matrix()) - lam_ref).norm(), 1e-9 * lam_ref.norm());
  EXPECT_LT((Eigen::VectorXd(up->normal_vector()) - eta_ref).norm(), 1e-9 * (1.0 + eta_ref.norm()));
}

TEST_P(UpdateForms, GateRejectsAnOutlierTrack) {
  const ErrorForm form = GetParam();
  TrackSetup su(form);
  su.track.obs[4] += Vec2(9.0, -6.0) * su.cfg.pixel_sigma_norm;  // an 11 px mismatch in one view
  su.cfg.max_reprojection_norm = 50.0;                           // let it through triangulation
  su.P.m() *= 0.01;                                              // clones known to ~0.5 mm / mrad
  auto up = std::make_unique<MsckfUpdate<N, kDim>>(su.cfg);
  linalg::GemmWorkspace ws;
  up->begin();
  const auto res = up->add_track(form, su.track, su.clones, su.P.m(), ws);
  EXPECT_EQ(res.status, (MsckfUpdate<N, kDim>::TrackStatus::kChi2));
  EXPECT_EQ(Eigen::MatrixXd(up->normal_matrix()).norm(), 0.0);  // nothing accumulated
  // The gate statistic against r_o^T (H_o P H_o^T + I)^-1 r_o formed explicitly.
  ProjectedRows ref;
  reference_rows(su, su.track, form, ref);
  ASSERT_TRUE(ref.ok);
  const Eigen::MatrixXd Pc = su.P.m().block(idx::clone(0), idx::clone(0), 6 * N, 6 * N);
  const Eigen::MatrixXd S = ref.Ho * Pc * ref.Ho.transpose() + Eigen::MatrixXd::Identity(ref.Ho.rows(), ref.Ho.rows());
  const double gamma_ref = test::llt_quadratic_form(S, ref.ro);
  ASSERT_TRUE(res.gate_full);
  EXPECT_NEAR(res.gamma, gamma_ref, 1e-9 * gamma_ref);
}

// Cholesky-QR compression equals Householder QR compression: same R^T R and R^T r, hence the same
// EKF update. Checked through compress() and apply() on one frame's tracks accumulated by add_track().
TEST_P(UpdateForms, CompressionEqualsHouseholderQrAndTheUpdateWithEveryRow) {
  const ErrorForm form = GetParam();
  TrackSetup su(form);
  auto up = std::make_unique<MsckfUpdate<N, kDim>>(su.cfg);
  linalg::GemmWorkspace ws;
  up->begin();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int kTracks = 6;
  constexpr int kRowsPerTrack = 2 * (N - 1) - 3;
  Eigen::MatrixXd H(kTracks * kRowsPerTrack, 6 * N);
  Eigen::VectorXd r(kTracks * kRowsPerTrack);
  for (int k = 0; k < kTracks; ++k) {
    const Vec3 p_f(2.0 * u(rng), 1.5 * u(rng), 6.0 + 2.0 * u(rng));
    const PointTrack<N> track = su.make_track(p_f, static_cast<std::uint64_t>(k + 1), rng);
    const auto res = up->add_track(form, track, su.clones, su.P.m(), ws);
    ASSERT_EQ(res.status, (MsckfUpdate<N, kDim>::TrackStatus::kUsed)) << "track " << k;
    ASSERT_EQ(res.rows, kRowsPerTrack);
    ProjectedRows ref;
    reference_rows(su, track, form, ref);
    ASSERT_TRUE(ref.ok);
    H.middleRows(k * kRowsPerTrack, kRowsPerTrack) = ref.Ho;
    r.segment(k * kRowsPerTrack, kRowsPerTrack) = ref.ro;
  }
  const int rank = up->compress();
  EXPECT_EQ(rank, up->rank());
  // Slot 0 has no observation: its 6 columns are zero and must not count.
  EXPECT_GT(rank, 0);
  EXPECT_LE(rank, 6 * (N - 1));

  Eigen::MatrixXd R_full;
  Eigen::VectorXd qtr_full;
  test::householder_r_and_qtb(H, r, R_full, qtr_full);
  const Eigen::MatrixXd R = R_full.topRows(6 * N);
  const Eigen::VectorXd qtr = qtr_full.head(6 * N);
  const Eigen::MatrixXd Hc = up->compressed_H().topRows(rank);
  const Eigen::VectorXd rc = up->compressed_r().head(rank);
  EXPECT_LT((Hc.transpose() * Hc - R.transpose() * R).norm(), 1e-9 * (R.transpose() * R).norm());
  EXPECT_LT((Hc.transpose() * rc - R.transpose() * qtr).norm(), 1e-9 * (R.transpose() * qtr).norm());

  // The EKF update with the compressed rows equals the update with every stacked row.
  const Eigen::MatrixXd P = su.P.m();
  Eigen::MatrixXd Hfull = Eigen::MatrixXd::Zero(H.rows(), kDim);
  Hfull.rightCols(6 * N) = H;
  const Eigen::MatrixXd S = Hfull * P * Hfull.transpose() + Eigen::MatrixXd::Identity(H.rows(), H.rows());
  const Eigen::MatrixXd K = P * Hfull.transpose() * test::inverse(S);
  const Eigen::VectorXd dx_ref = K * r;
  const Eigen::MatrixXd P_ref = P - K * S * K.transpose();
  Vec<kDim> dx;
  auto Pbuf = std::make_unique<linalg::Buffer<kDim, kDim>>();
  Pbuf->m() = P;
  ASSERT_TRUE(up->apply(Pbuf->m(), ws, dx));
  EXPECT_LT((dx - dx_ref).norm(), 1e-8 * dx_ref.norm());
  EXPECT_LT((Eigen::MatrixXd(Pbuf->m()) - P_ref).norm(), 1e-8 * P_ref.norm());
}

INSTANTIATE_TEST_SUITE_P(BothForms, UpdateForms, ::testing::Values(ErrorForm::kRightInvariant, ErrorForm::kStandard));

}  // namespace
}  // namespace plv
