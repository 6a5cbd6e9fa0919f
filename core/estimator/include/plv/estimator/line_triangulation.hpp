#pragma once
// Line triangulation from two or more views by intersecting the back-projected planes (the dual
// Plücker matrix method generalised to many views), then Levenberg-Marquardt refinement of the orthonormal
// parameters on the line residual (eq. 10) over all observations (eq. 23), with the VP residual
// (eq. 13) added for structural lines (eq. 24). Degenerate geometry is rejected with a reason.
#include <algorithm>
#include <cmath>

#include "plv/estimator/line_model.hpp"
#include "plv/estimator/vp_model.hpp"

namespace plv {

enum class LineTriangulationStatus : std::uint8_t {
  kOk,
  kTooFewViews,
  kSmallParallax,        ///< the back-projected planes are (nearly) the same plane
  kThroughCameraCentre,  ///< the line (nearly) passes through a camera centre: its image is a point
  kBehindCamera,
  kOutOfRange,
  kLargeResidual,
  kRankDeficient,  ///< the linearised line block has rank < 4: no null space to project onto
};

const char* to_string(LineTriangulationStatus s);

struct LineView {
  const CameraClone* clone;
  Vec2 uv_s, uv_e;  ///< segment endpoints, normalised plane
  bool has_vp = false;
  Vec2 vp = Vec2::Zero();  ///< vanishing point of the line's direction in this view, if structural
  double vp_weight = 1.0;  ///< weight of the VP residual relative to the line residual: (sigma_line / sigma_vp)^2
};

struct LineTriangulationOptions {
  double min_plane_angle_rad = kDegToRad;
  double min_centre_distance_m = 0.1;
  double max_distance_m = 60.0;
  double max_rms_residual = 8.0 / 458.0;  ///< normalised-plane RMS endpoint distance
  int iterations = 30;                    // LM steps (each rotation step is capped at 0.1 rad)
};

/// Back-projected plane of a segment in G: normal a (unit), offset b, a^T x + b = 0.
inline void segment_plane(const LineView& v, Vec3& a, double& b) {
  const Vec3 ps(v.uv_s.x(), v.uv_s.y(), 1.0), pe(v.uv_e.x(), v.uv_e.y(), 1.0);
  a = (v.clone->R_G_C * ps.cross(pe)).normalized();
  b = -a.dot(v.clone->p_C_in_G);
}

/// Linear estimate and degeneracy checks.
LineTriangulationStatus triangulate_line_linear(const LineView* views, int n, const LineTriangulationOptions& opt,
                                                PluckerLine& L);

/// Normal equations of the line (+ VP) residuals at o; returns the cost (sum of squared, weighted
/// residuals) and the sum of squared line residuals in line_sq.
double line_normal_equations(const LineView* views, int n, const LineTriangulationOptions& opt,
                             const OrthonormalLine& o, Mat4* JtJ, Vec4* Jtr, double* line_sq);

/// Refine o by Levenberg-Marquardt (globally-defined line error, eq. 31) on the line residuals of
/// all views (eq. 23), plus the VP residuals of the views that have one (eq. 24). A step is taken
/// only if it lowers the cost. Returns the RMS line residual.
double refine_line(const LineView* views, int n, const LineTriangulationOptions& opt, OrthonormalLine& o);

/// A structural line's direction from its views' VPs: the principal axis of the VP rays in G,
/// R_G_C (h, 1) / |(h, 1)|, each weighted by its angular information vp_weight (1 + |h|^2)^2 (a
/// VP's normalised-plane sigma is about (1 + |h|^2) times its angular one). False without VPs.
bool direction_from_vps(const LineView* views, int n, Vec3& d);

/// Parameters (t, s) of the closest approach between the ray c + t r and the line L = p0 + s d^
/// (p0 its point closest to the origin, d^ its unit direction): min |c + t r - (p0 + s d^)|^2.
/// Non-finite when the ray is parallel to the line.
Vec2 ray_line_closest_params(const Vec3& c, const Vec3& r, const PluckerLine& L);

/// The point of line L (in G) closest to the ray through uv of a view; false if the ray is (nearly)
/// parallel to the line.
bool point_on_line_seen_at(const PluckerLine& L, const LineView& v, const Vec2& uv, Vec3& p);

/// Linear triangulation, refinement and final checks. A structural line (VPs in some views) starts
/// the refinement from the better of the plane intersection and the line along its VP direction:
/// short-baseline planes fix the direction far less well than a VP does, and from a poor direction
/// the VP residuals can pull the refinement to the line at infinity.
LineTriangulationStatus triangulate_line(const LineView* views, int n, const LineTriangulationOptions& opt,
                                         OrthonormalLine& o);

}  // namespace plv
