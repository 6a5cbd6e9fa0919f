// The line update (MsckfUpdate::add_line_track): its implicit null-space projection and accumulation
// equal an explicit Householder projection of the stacked, whitened line and VP rows (4-column line
// block), in all four combinations of clone and line error forms; the chi-square gate rejects a line
// with a mismatched endpoint or a wrong vanishing point, and accepts the clean track.
#include <gtest/gtest.h>

#include <random>
#include <tuple>
#include <vector>

#include "common/ref_math.hpp"  // the dense decompositions, compiled once in plv_test_math
#include "msckf_update_8.hpp"   // MsckfUpdate<8, 63>, compiled once in plv_test_update8

namespace plv {
namespace {

constexpr int N = test::kUpdateWindow;
constexpr int kDim = test::kUpdateDim;
using Update = MsckfUpdate<N, kDim>;

struct LineSetup {
  std::array<CameraClone, N> clones;
  LineTrack<N> track;
  linalg::Buffer<kDim, kDim> P;
  FilterConfig cfg;
  Vec3 a = Vec3(-0.6, -0.4, 6.0), b = Vec3(0.5, 0.7, 6.8);  // the segment in G

  LineSetup(ErrorForm form, LineErrorForm line_form) {
    cfg.error_form = form;
    cfg.line_error_form = line_form;
    std::mt19937_64 rng(9);
    std::normal_distribution<double> n;
    for (int s = 0; s < N; ++s) {
      clones[s].R_G_C = so3::Exp(Vec3(0.01 * s, 0.03 * s, -0.01 * s));
      clones[s].p_C_in_G = Vec3(0.2 * s, -0.05 * s, 0.05 * s);
    }
    track.id = 3;
    const Vec3 d = (b - a).normalized();
    for (int s = 1; s < N; ++s) {  // 7 views, slot 0 unused
      LineMeasurement& m = track.obs[s];
      const auto proj = [&](const Vec3& p) {
        const Vec3 pc = clones[s].R_G_C.transpose() * (p - clones[s].p_C_in_G);
        return Vec2(pc.head<2>() / pc.z());
      };
      m.uv_s = proj(a) + cfg.line_sigma_norm * Vec2(n(rng), n(rng));
      m.uv_e = proj(b) + cfg.line_sigma_norm * Vec2(n(rng), n(rng));
      if (s % 2 == 1) {  // a VP in every other view, with its own sigma
        const Vec3 dC = clones[s].R_G_C.transpose() * d;
        m.has_vp = true;
        m.vp_uv = dC.head<2>() / dC.z();
        m.vp_sigma = (1.0 + 0.5 * s) * cfg.vp_sigma_norm;
        m.vp_uv += m.vp_sigma * Vec2(n(rng), n(rng));
      }
      track.slot_mask |= std::uint64_t{1} << s;
    }
    Eigen::MatrixXd J = Eigen::MatrixXd::Random(kDim, kDim);
    P.m() = 1e-6 * J * J.transpose() + 1e-6 * Eigen::MatrixXd::Identity(kDim, kDim);
  }

  std::vector<int> slots() const {
    std::vector<int> out;
    for (int s = 0; s < N; ++s)
      if ((track.slot_mask >> s) & 1U) out.push_back(s);
    return out;
  }
};

/// The projected rows H_o, r_o of a reference.
struct ProjectedRows {
  Eigen::MatrixXd Ho;
  Eigen::VectorXd ro;
  bool ok = false;
};

/// Reference for the update's projected rows: triangulate as the update does (VPs weighted by
/// their own sigma), stack the whitened rows, and project onto the left null space of the line
/// block with a full Householder QR. (A failed ASSERT returns early with ok == false.)
void reference_rows(const LineSetup& su, ErrorForm form, LineErrorForm line_form, ProjectedRows& ref) {
  const std::vector<int> slots = su.slots();
  std::vector<LineView> views;
  for (const int s : slots) {
    const LineMeasurement& m = su.track.obs[s];
    const double ratio = m.has_vp ? su.cfg.line_sigma_norm / m.vp_sigma : 1.0;
    views.push_back(LineView{&su.clones[s], m.uv_s, m.uv_e, m.has_vp, m.vp_uv, ratio * ratio});
  }
  LineTriangulationOptions opt;
  opt.max_rms_residual = su.cfg.max_reprojection_norm * su.cfg.line_sigma_norm;
  opt.min_centre_distance_m = su.cfg.min_depth_m;
  opt.max_distance_m = su.cfg.max_depth_m;
  OrthonormalLine o;
  ASSERT_EQ(triangulate_line(views.data(), static_cast<int>(views.size()), opt, o), LineTriangulationStatus::kOk);
  int m = 0;
  for (const LineView& v : views) m += v.has_vp ? 4 : 2;
  Eigen::MatrixXd Hl(m, 4), Hx = Eigen::MatrixXd::Zero(m, 6 * N);
  Eigen::VectorXd r(m);
  int row = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    Vec2 ri;
    Mat<2, 6> Hc;
    Mat<2, 4> Hli;
    ASSERT_TRUE(line_residual(form, line_form, su.clones[slots[i]], o, views[i].uv_s, views[i].uv_e, ri, &Hc, &Hli));
    double w = 1.0 / su.cfg.line_sigma_norm;
    for (int k = 0; k < 2; ++k) {
      r.segment<2>(row) = w * ri;
      Hx.block<2, 6>(row, 6 * slots[i]) = w * Hc;
      Hl.block<2, 4>(row, 0) = w * Hli;
      row += 2;
      if (k == 1 || !views[i].has_vp) break;
      ASSERT_TRUE(vp_residual(line_form, su.clones[slots[i]], o, views[i].vp, ri, &Hc, &Hli));
      w = 1.0 / su.track.obs[slots[i]].vp_sigma;
    }
  }
  ASSERT_EQ(row, m);
  const Eigen::MatrixXd Q = test::householder_q(Hl);
  const Eigen::MatrixXd A = Q.rightCols(m - 4);  // orthonormal, A^T Hl = 0
  ASSERT_LT((A.transpose() * Hl).norm(), 1e-9 * Hl.norm());
  ref.Ho = A.transpose() * Hx;
  ref.ro = A.transpose() * r;
  ref.ok = true;
}

class LineUpdateForms : public ::testing::TestWithParam<std::tuple<ErrorForm, LineErrorForm>> {};

TEST_P(LineUpdateForms, AccumulationEqualsExplicitHouseholderProjection) {
  const auto [form, line_form] = GetParam();
  LineSetup su(form, line_form);
  auto up = std::make_unique<Update>(su.cfg);
  up->begin();
  const auto res = up->add_line_track(form, line_form, su.track, su.clones, su.P.m(), true);
  ASSERT_EQ(res.status, Update::TrackStatus::kUsed) << to_string(res.geometry);
  EXPECT_EQ(res.vp_rows, 2 * 4);
  EXPECT_EQ(res.rows, 2 * 7 + 2 * 4 - 4);

  ProjectedRows ref;
  reference_rows(su, form, line_form, ref);
  ASSERT_TRUE(ref.ok);
  const Eigen::MatrixXd& Ho = ref.Ho;
  const Eigen::VectorXd& ro = ref.ro;
  const Eigen::MatrixXd lam_ref = Ho.transpose() * Ho;
  const Eigen::VectorXd eta_ref = Ho.transpose() * ro;
  EXPECT_LT((Eigen::MatrixXd(up->normal_matrix()) - lam_ref).norm(), 1e-9 * lam_ref.norm());
  EXPECT_LT((Eigen::VectorXd(up->normal_vector()) - eta_ref).norm(), 1e-9 * (1.0 + eta_ref.norm()));
}

TEST_P(LineUpdateForms, GateRejectsAMismatchedEndpointAndAWrongVanishingPoint) {
  const auto [form, line_form] = GetParam();
  for (int which = 0; which < 3; ++which) {
    LineSetup su(form, line_form);
    su.P.m() *= 0.01;                     // clones known to ~0.1 mm / 0.1 mrad
    su.cfg.max_reprojection_norm = 50.0;  // let outliers through triangulation to the gate
    if (which == 1) su.track.obs[4].uv_e += Vec2(-6.0, 9.0) * su.cfg.line_sigma_norm;  // 11 px off the line
    if (which == 2) {
      LineMeasurement& v = su.track.obs[3];
      v.vp_uv += Vec2(12.0, 0.0) * v.vp_sigma;  // a VP 12 sigma away
    }
    auto up = std::make_unique<Update>(su.cfg);
    up->begin();
    const auto res = up->add_line_track(form, line_form, su.track, su.clones, su.P.m(), true);
    if (which == 0) {
      EXPECT_EQ(res.status, Update::TrackStatus::kUsed) << "the clean track passes";
    } else {
      EXPECT_EQ(res.status, Update::TrackStatus::kChi2) << "case " << which;
      EXPECT_EQ(Eigen::MatrixXd(up->normal_matrix()).norm(), 0.0) << "nothing accumulated";
    }
    // The gate statistic against r_o^T (H_o P H_o^T + I)^-1 r_o formed explicitly.
    ProjectedRows ref;
    reference_rows(su, form, line_form, ref);
    ASSERT_TRUE(ref.ok);
    const Eigen::MatrixXd Pc = su.P.m().block(idx::clone(0), idx::clone(0), 6 * N, 6 * N);
    const Eigen::MatrixXd S =
        ref.Ho * Pc * ref.Ho.transpose() + Eigen::MatrixXd::Identity(ref.Ho.rows(), ref.Ho.rows());
    const double gamma_ref = test::llt_quadratic_form(S, ref.ro);
    if (res.gate_full) {
      EXPECT_NEAR(res.gamma, gamma_ref, 1e-9 * gamma_ref) << "case " << which;
    } else {
      EXPECT_NEAR(res.gamma, ref.ro.squaredNorm(), 1e-9 * gamma_ref) << "case " << which;
      EXPECT_LE(gamma_ref, res.gamma * (1.0 + 1e-12)) << "case " << which;
    }
    if (which != 0) {
      EXPECT_TRUE(res.gate_full) << "case " << which;
    }
  }
}

TEST(LineUpdate, DegenerateLinesAreRejectedWithTheirReason) {
  const auto reason = [](LineSetup& su, bool vps) {
    auto up = std::make_unique<Update>(su.cfg);
    up->begin();
    const auto res =
        up->add_line_track(ErrorForm::kRightInvariant, LineErrorForm::kGlobal, su.track, su.clones, su.P.m(), vps);
    EXPECT_EQ(Eigen::MatrixXd(up->normal_matrix()).norm(), 0.0) << "nothing accumulated";
    return res.geometry;
  };
  {  // Too far: the line is about 6 m away.
    LineSetup su(ErrorForm::kRightInvariant, LineErrorForm::kGlobal);
    su.cfg.max_depth_m = 3.0;
    EXPECT_EQ(reason(su, true), LineTriangulationStatus::kOutOfRange);
  }
  {  // One view only.
    LineSetup su(ErrorForm::kRightInvariant, LineErrorForm::kGlobal);
    su.track.slot_mask = std::uint64_t{1} << 3;
    EXPECT_EQ(reason(su, true), LineTriangulationStatus::kTooFewViews);
  }
  {  // Two views see another segment, 40 px away: a large residual after refinement.
    LineSetup su(ErrorForm::kRightInvariant, LineErrorForm::kGlobal);
    for (int s = 2; s < N; s += 3) {
      su.track.obs[s].uv_s.y() += 40.0 * su.cfg.line_sigma_norm;
      su.track.obs[s].uv_e.y() += 40.0 * su.cfg.line_sigma_norm;
    }
    EXPECT_EQ(reason(su, false), LineTriangulationStatus::kLargeResidual);
  }
}

INSTANTIATE_TEST_SUITE_P(AllForms, LineUpdateForms,
                         ::testing::Combine(::testing::Values(ErrorForm::kRightInvariant, ErrorForm::kStandard),
                                            ::testing::Values(LineErrorForm::kGlobal, LineErrorForm::kLocal)));

}  // namespace
}  // namespace plv
