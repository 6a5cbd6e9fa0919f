#pragma once
// Point triangulation from all views of a track: linear (midpoint normal equations), then
// Gauss-Newton on the reprojection error. Degenerate geometry is rejected with a reason.
#include <Eigen/Eigenvalues>
#include <cmath>

#include "plv/estimator/point_model.hpp"

namespace plv {

enum class TriangulationStatus : std::uint8_t {
  kOk,
  kTooFewViews,
  kLowParallax,
  kIllConditioned,
  kBehindCamera,
  kOutOfRange,
  kLargeResidual,
  kRankDeficient,  ///< the linearised landmark block has rank < 3: no null space to project onto
};

inline const char* to_string(TriangulationStatus s) {
  switch (s) {
    case TriangulationStatus::kOk: return "ok";
    case TriangulationStatus::kTooFewViews: return "too few views";
    case TriangulationStatus::kLowParallax: return "low parallax";
    case TriangulationStatus::kIllConditioned: return "ill-conditioned";
    case TriangulationStatus::kBehindCamera: return "behind camera";
    case TriangulationStatus::kOutOfRange: return "out of range";
    case TriangulationStatus::kLargeResidual: return "large residual";
    case TriangulationStatus::kRankDeficient: return "rank-deficient landmark Jacobian";
  }
  return "?";
}

struct TriangulationOptions {
  double min_parallax_rad = 0.5 * kDegToRad;
  double min_depth_m = 0.1;
  double max_depth_m = 60.0;
  double max_rms_residual = 8.0 / 458.0;  ///< normalised-plane RMS reprojection bound
  int gauss_newton_iterations = 6;
};

struct TriangulationView {
  const CameraClone* clone;
  Vec2 uv;
};

inline TriangulationStatus triangulate_point(const TriangulationView* views, int n, const TriangulationOptions& opt,
                                             Vec3& p_f_in_G) {
  if (n < 2) return TriangulationStatus::kTooFewViews;
  // Linear: the point minimising the sum of squared distances to the viewing rays. Parallax: the
  // largest angle between the first or the last ray and any other (the views are in time order, so
  // these are the extremes of the motion).
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  const Vec3 first = (views[0].clone->R_G_C * Vec3(views[0].uv.x(), views[0].uv.y(), 1.0)).normalized();
  const Vec3 last = (views[n - 1].clone->R_G_C * Vec3(views[n - 1].uv.x(), views[n - 1].uv.y(), 1.0)).normalized();
  double min_cos = 1.0;
  for (int i = 0; i < n; ++i) {
    const Vec3 dir = (views[i].clone->R_G_C * Vec3(views[i].uv.x(), views[i].uv.y(), 1.0)).normalized();
    min_cos = std::min(min_cos, std::min(dir.dot(first), dir.dot(last)));
    const Mat3 Q = Mat3::Identity() - dir * dir.transpose();
    A += Q;
    b += Q * views[i].clone->p_C_in_G;
  }
  if (min_cos > std::cos(opt.min_parallax_rad)) return TriangulationStatus::kLowParallax;
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(A, Eigen::EigenvaluesOnly);
  const Vec3 ev = eig.eigenvalues();
  if (!(ev(0) > 1e-9 * ev(2))) return TriangulationStatus::kIllConditioned;
  Vec3 p = A.inverse() * b;  // 3x3: closed form

  // Gauss-Newton on the normalised-plane reprojection error.
  for (int it = 0; it < opt.gauss_newton_iterations; ++it) {
    Mat3 JtJ = Mat3::Zero();
    Vec3 Jtr = Vec3::Zero();
    for (int i = 0; i < n; ++i) {
      Vec2 r;
      Mat<2, 3> Hf;
      if (!point_residual(ErrorForm::kStandard, *views[i].clone, p, views[i].uv, r, nullptr, &Hf)) {
        return TriangulationStatus::kBehindCamera;
      }
      JtJ.noalias() += Hf.transpose() * Hf;
      Jtr.noalias() += Hf.transpose() * r;
    }
    const Vec3 dp = JtJ.inverse() * Jtr;
    if (!dp.allFinite()) return TriangulationStatus::kIllConditioned;
    p += dp;
    if (dp.squaredNorm() < 1e-12 * p.squaredNorm()) break;  // converged to 1e-6 of the range
  }

  double sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec3 p_in_C = views[i].clone->R_G_C.transpose() * (p - views[i].clone->p_C_in_G);
    if (!(p_in_C.z() > opt.min_depth_m)) return TriangulationStatus::kBehindCamera;
    if (p_in_C.z() > opt.max_depth_m) return TriangulationStatus::kOutOfRange;
    sq += (views[i].uv - p_in_C.head<2>() / p_in_C.z()).squaredNorm();
  }
  if (!(std::sqrt(sq / n) <= opt.max_rms_residual)) return TriangulationStatus::kLargeResidual;
  p_f_in_G = p;
  return TriangulationStatus::kOk;
}

}  // namespace plv
