// The point update's per-track accumulation equals the explicit Householder null-space projection
// of the stacked rows, in both error forms; the gate rejects an outlier track.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "plv/estimator/msckf_update.hpp"

namespace plv {
namespace {

constexpr int N = 8;
constexpr int kDim = 15 + 6 * N;

struct TrackSetup {
  std::array<CameraClone, N> clones;
  PointTrack<N> track;
  linalg::Buffer<kDim, kDim> P;
  FilterConfig cfg;
  Vec3 p_f = Vec3(0.5, -0.3, 7.0);

  explicit TrackSetup(ErrorForm form) {
    cfg.error_form = form;
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n;
    for (int s = 0; s < N; ++s) {
      clones[s].R_G_C = so3::Exp(Vec3(0.01 * s, 0.02 * s, -0.01 * s));
      clones[s].p_C_in_G = Vec3(0.15 * s, 0.01 * s, 0.05 * s);
    }
    track.id = 1;
    for (int s = 1; s < N; s += 1) {  // 7 views, slot 0 unused
      const Vec3 pc = clones[s].R_G_C.transpose() * (p_f - clones[s].p_C_in_G);
      track.obs[s] = pc.head<2>() / pc.z() + cfg.pixel_sigma_norm * Vec2(n(rng), n(rng));
      track.slot_mask |= std::uint64_t{1} << s;
    }
    Eigen::MatrixXd J = Eigen::MatrixXd::Random(kDim, kDim);
    P.m() = 1e-6 * J * J.transpose() + 1e-6 * Eigen::MatrixXd::Identity(kDim, kDim);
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
void reference_rows(const TrackSetup& su, ErrorForm form, ProjectedRows& ref) {
  std::vector<TriangulationView> views;
  std::vector<int> slots;
  for (int s = 0; s < N; ++s)
    if ((su.track.slot_mask >> s) & 1U) {
      views.push_back(TriangulationView{&su.clones[s], su.track.obs[s]});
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
  ASSERT_TRUE(nullspace_project(Hf.data(), Hx.data(), 6 * N, r.data(), m, m));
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
  reference_rows(su, form, ref);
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
  reference_rows(su, form, ref);
  ASSERT_TRUE(ref.ok);
  const Eigen::MatrixXd S = ref.Ho * su.P.m().block<6 * N, 6 * N>(idx::clone(0), idx::clone(0)) * ref.Ho.transpose() +
                            Eigen::MatrixXd::Identity(ref.Ho.rows(), ref.Ho.rows());
  const double gamma_ref = ref.ro.dot(S.llt().solve(ref.ro));
  ASSERT_TRUE(res.gate_full);
  EXPECT_NEAR(res.gamma, gamma_ref, 1e-9 * gamma_ref);
}

INSTANTIATE_TEST_SUITE_P(BothForms, UpdateForms, ::testing::Values(ErrorForm::kRightInvariant, ErrorForm::kStandard));

}  // namespace
}  // namespace plv
