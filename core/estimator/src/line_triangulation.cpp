// Line triangulation and refinement (declarations and the method: line_triangulation.hpp). Kept out
// of the header: its eigen-solvers and LM instantiate ~20 s of Eigen templates per translation unit.
#include "plv/estimator/line_triangulation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include "plv/estimator/types.hpp"

namespace plv {

const char* to_string(LineTriangulationStatus s) {
  switch (s) {
    case LineTriangulationStatus::kOk: return "ok";
    case LineTriangulationStatus::kTooFewViews: return "too few views";
    case LineTriangulationStatus::kSmallParallax: return "small parallax (or motion along the line)";
    case LineTriangulationStatus::kThroughCameraCentre: return "line through a camera centre";
    case LineTriangulationStatus::kBehindCamera: return "behind camera";
    case LineTriangulationStatus::kOutOfRange: return "out of range";
    case LineTriangulationStatus::kLargeResidual: return "large residual";
    case LineTriangulationStatus::kRankDeficient: return "rank-deficient line Jacobian";
  }
  return "?";
}

LineTriangulationStatus triangulate_line_linear(const LineView* views, int n, const LineTriangulationOptions& opt,
                                                PluckerLine& L) {
  if (n < 2) return LineTriangulationStatus::kTooFewViews;
  // The planes' normals must spread by a minimum angle (this also catches motion along the line).
  Mat<64, 4> A;
  if (n > 64) n = 64;
  double max_sin = 0.0;
  Vec3 a0;
  double b0;
  segment_plane(views[0], a0, b0);
  for (int i = 0; i < n; ++i) {
    Vec3 a;
    double b;
    segment_plane(views[i], a, b);
    A.row(i) << a.transpose(), b;
    max_sin = std::max(max_sin, a.cross(a0).norm());
  }
  if (max_sin < std::sin(opt.min_plane_angle_rad)) return LineTriangulationStatus::kSmallParallax;
  // The line is the 2-D null space of the stacked planes (homogeneous points X with A X = 0).
  const Mat4 AtA = A.topRows(n).transpose() * A.topRows(n);
  Eigen::SelfAdjointEigenSolver<Mat<4, 4>> eig(AtA);
  const Vec4 X1 = eig.eigenvectors().col(0), X2 = eig.eigenvectors().col(1);
  // Plücker from two homogeneous points (x1, w1), (x2, w2): d = w1 x2 - w2 x1, n = x1 × x2.
  L.d = X1(3) * X2.head<3>() - X2(3) * X1.head<3>();
  L.n = X1.head<3>().cross(X2.head<3>());
  if (!(L.d.norm() > 1e-12)) return LineTriangulationStatus::kSmallParallax;
  for (int i = 0; i < n; ++i) {
    const PluckerLine Lc = line_to_camera(L, views[i].clone->R_G_C, views[i].clone->p_C_in_G);
    if (Lc.n.norm() / Lc.d.norm() < opt.min_centre_distance_m) return LineTriangulationStatus::kThroughCameraCentre;
  }
  return LineTriangulationStatus::kOk;
}

double line_normal_equations(const LineView* views, int n, const LineTriangulationOptions& opt,
                             const OrthonormalLine& o, Mat4* JtJ, Vec4* Jtr, double* line_sq) {
  (void)opt;
  double cost = 0.0, lsq = 0.0;
  if (JtJ != nullptr) JtJ->setZero();
  if (Jtr != nullptr) Jtr->setZero();
  const LineLinearization lin(LineErrorForm::kGlobal, o, JtJ != nullptr);
  for (int i = 0; i < n; ++i) {
    Vec2 r;
    Mat<2, 4> H;
    Mat<2, 4>* Hp = JtJ != nullptr ? &H : nullptr;
    if (line_residual(ErrorForm::kRightInvariant, *views[i].clone, lin, views[i].uv_s, views[i].uv_e, r, nullptr, Hp)) {
      lsq += r.squaredNorm();
      if (JtJ != nullptr) {
        JtJ->noalias() += H.transpose() * H;
        Jtr->noalias() += H.transpose() * r;
      }
    } else {
      lsq += 1e6;  // degenerate image: a large penalty keeps LM away
    }
    if (views[i].has_vp && vp_residual(*views[i].clone, lin, views[i].vp, r, nullptr, Hp)) {
      const double w = views[i].vp_weight;
      cost += w * r.squaredNorm();
      if (JtJ != nullptr) {
        JtJ->noalias() += w * H.transpose() * H;
        Jtr->noalias() += w * H.transpose() * r;
      }
    }
  }
  if (line_sq != nullptr) *line_sq = lsq;
  return cost + lsq;
}

double refine_line(const LineView* views, int n, const LineTriangulationOptions& opt, OrthonormalLine& o) {
  Mat4 JtJ;
  Vec4 Jtr;
  double lsq = 0.0;
  double cost = line_normal_equations(views, n, opt, o, &JtJ, &Jtr, &lsq);
  double lambda = 1e-4 * JtJ.trace() / 4.0;
  for (int it = 0; it < opt.iterations; ++it) {
    Mat4 A = JtJ;
    A.diagonal().array() += lambda;
    Vec4 delta = A.ldlt().solve(Jtr);
    if (!delta.allFinite()) break;
    // Trust region on the rotation: the line residual is blind to the line's mirror image through a
    // camera centre, and a large step can land on it.
    const double rot = delta.head<3>().norm();
    if (rot > 0.1) delta *= 0.1 / rot;
    OrthonormalLine cand = retract_line(LineErrorForm::kGlobal, o, delta);
    cand.phi = std::clamp(cand.phi, 1e-9, kPi / 2.0);
    // A rejected or a converged step needs only the candidate's cost. When the Gauss-Newton model
    // predicts that this step converges (decrease 2 delta^T J^T r - delta^T J^T J delta below the
    // stopping test's 1e-10 cost, with a margin of 10, or a negligible step), evaluate the cost
    // alone first and the normal equations only if the step is accepted without converging; otherwise
    // the candidate's normal equations come with its cost (an accepted step, the usual case, then
    // needs one evaluation of the views, not two). Either order takes the same steps.
    const double predicted = delta.dot(2.0 * Jtr - JtJ * delta);
    const bool tiny = delta.squaredNorm() < 1e-16;
    Mat4 cand_JtJ;
    Vec4 cand_Jtr;
    double cand_lsq = 0.0;
    double cand_cost = 0.0;
    const bool cost_first = tiny || predicted < 1e-9 * cost;
    if (cost_first) {
      cand_cost = line_normal_equations(views, n, opt, cand, nullptr, nullptr, &cand_lsq);
    } else {
      cand_cost = line_normal_equations(views, n, opt, cand, &cand_JtJ, &cand_Jtr, &cand_lsq);
    }
    if (cand_cost < cost) {
      const bool converged = cost - cand_cost < 1e-10 * cost || tiny;
      o = cand;
      lambda = std::max(lambda / 3.0, 1e-12);
      if (converged) {
        cost = cand_cost;
        lsq = cand_lsq;
        break;
      }
      if (cost_first) cand_cost = line_normal_equations(views, n, opt, cand, &cand_JtJ, &cand_Jtr, &cand_lsq);
      cost = cand_cost;
      lsq = cand_lsq;
      JtJ = cand_JtJ;
      Jtr = cand_Jtr;
    } else {
      lambda *= 4.0;
    }
  }
  return std::sqrt(lsq / (2.0 * n));
}

bool direction_from_vps(const LineView* views, int n, Vec3& d) {
  Mat3 S = Mat3::Zero();
  int count = 0;
  for (int i = 0; i < n; ++i) {
    if (!views[i].has_vp) continue;
    const Vec3 h(views[i].vp.x(), views[i].vp.y(), 1.0);
    const Vec3 ray = views[i].clone->R_G_C * h.normalized();
    const double w = views[i].vp_weight * h.squaredNorm() * h.squaredNorm();
    S.noalias() += w * ray * ray.transpose();
    ++count;
  }
  if (count == 0) return false;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(S);
  d = eig.eigenvectors().col(2);
  return d.allFinite();
}

Vec2 ray_line_closest_params(const Vec3& c, const Vec3& r, const PluckerLine& L) {
  const Vec3 dl = L.d / L.d.norm();
  const Vec3 q = line_closest_point(L) - c;
  const Mat2 M = (Mat2() << r.dot(r), -r.dot(dl), -r.dot(dl), 1.0).finished();
  return M.inverse() * Vec2(r.dot(q), -dl.dot(q));
}

bool point_on_line_seen_at(const PluckerLine& L, const LineView& v, const Vec2& uv, Vec3& p) {
  const Vec3 ray = v.clone->R_G_C * Vec3(uv.x(), uv.y(), 1.0);
  const Vec3 dl = L.d.normalized();
  // det of the 2x2 normal matrix of ray_line_closest_params: |r|^2 - (r . d^)^2
  if (!(std::abs(ray.squaredNorm() - ray.dot(dl) * ray.dot(dl)) > 1e-12 * ray.squaredNorm())) return false;
  const Vec2 ts = ray_line_closest_params(v.clone->p_C_in_G, ray, L);
  p = line_closest_point(L) + ts(1) * dl;
  return p.allFinite();
}

LineTriangulationStatus triangulate_line(const LineView* views, int n, const LineTriangulationOptions& opt,
                                         OrthonormalLine& o) {
  PluckerLine L;
  const LineTriangulationStatus s = triangulate_line_linear(views, n, opt, L);
  if (s != LineTriangulationStatus::kOk) return s;
  o = to_orthonormal(L);
  // The structural start: the VP direction through the point of the plane solution that the
  // middle view sees at its segment's midpoint (depth from the planes, direction from the VPs).
  Vec3 d_vp, p_mid;
  const LineView& mid = views[n / 2];
  if (direction_from_vps(views, n, d_vp) && point_on_line_seen_at(L, mid, 0.5 * (mid.uv_s + mid.uv_e), p_mid)) {
    PluckerLine L_vp;
    L_vp.d = d_vp;
    L_vp.n = p_mid.cross(d_vp);
    const OrthonormalLine o_vp = to_orthonormal(L_vp);
    if (line_normal_equations(views, n, opt, o_vp, nullptr, nullptr, nullptr) <
        line_normal_equations(views, n, opt, o, nullptr, nullptr, nullptr)) {
      o = o_vp;
    }
  }
  const double rms = refine_line(views, n, opt, o);
  const PluckerLine Lr = to_plucker(o);
  for (int i = 0; i < n; ++i) {
    // The segment's endpoints back-projected onto the line must lie in front of the camera.
    const PluckerLine Lc = line_to_camera(Lr, views[i].clone->R_G_C, views[i].clone->p_C_in_G);
    const double dist = Lc.n.norm() / Lc.d.norm();
    if (dist < opt.min_centre_distance_m) return LineTriangulationStatus::kThroughCameraCentre;
    if (dist > opt.max_distance_m) return LineTriangulationStatus::kOutOfRange;
    for (const Vec2& uv : {views[i].uv_s, views[i].uv_e}) {
      // The point of the line seen along the ray t (u, v, 1) must have t > 0.
      const Vec2 ts = ray_line_closest_params(Vec3::Zero(), Vec3(uv.x(), uv.y(), 1.0), Lc);
      if (!(ts(0) > 0.0)) return LineTriangulationStatus::kBehindCamera;
    }
  }
  if (!(rms <= opt.max_rms_residual)) return LineTriangulationStatus::kLargeResidual;
  return LineTriangulationStatus::kOk;
}
}  // namespace plv
