#pragma once
// Manhattan vanishing points with the two-line method of Lu et al. 2017 ("2-line exhaustive
// searching for real-time vanishing point estimation in Manhattan world"): a hypothesis for the first
// VP is the intersection of two lines' interpretation planes (v1 = n_i x n_j); the second VP lies on
// the great circle orthogonal to v1, where every other line votes for the direction n_k x v1 in a
// histogram over the circle's angle modulo 90 degrees (v2 and v3 are 90 degrees apart on it); the
// third is v3 = v1 x v2. A triplet scores the summed length of the lines consistent with one of its
// VPs. Lu et al. score by a polar grid of line intersections; scoring by direct line support, as here,
// is the same criterion without the grid. The best triplet is refined as one rotation (Gauss-Newton
// on the lines' n . d residuals, weighted by squared length), each VP's sigma taken from that fit's
// covariance, and matched to the previous frame's triplet (carried by the rotation prior, if any) so
// that VP ids and signs persist.
//
// Consistency of line k with a direction d: the angle, at the segment's midpoint m, between the
// segment and the great circle through m and d (the image-space angle Lu et al. use). All geometry is
// on the undistorted normalised plane / unit sphere of the camera frame. No heap.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "plv/frontend/packet.hpp"

namespace plv::frontend {

struct VpConfig {
  int hypotheses = 60;            ///< two-line hypotheses for the first VP per frame
  double inlier_angle_deg = 1.5;  ///< line-to-VP consistency threshold
  int min_lines_per_vp = 4;       ///< a VP is reported with at least this many lines
  int histogram_bins = 90;        ///< over the 90 degrees of the second VP's circle
  double min_sigma_deg = 0.2;     ///< floor of the reported angular sigma
  double max_sigma_deg = 1.0;     ///< VPs less certain than this (e.g. nearly concurrent lines) are not reported
  double track_angle_deg = 3.0;   ///< a VP keeps its id if within this of a predicted previous VP
  int refine_iterations = 4;      ///< assignment + Gauss-Newton rounds
  double switch_ratio = 1.1;      ///< a new triplet replaces the carried one if it scores this much more
  std::uint64_t seed = 0x9e3779b97f4a7c15ULL;
};

struct VpResult {
  int num_vps = 0;                     ///< reported VPs (>= min_lines_per_vp lines, sigma <= max_sigma_deg)
  std::array<Eigen::Vector3d, 3> dir;  ///< unit directions in the camera frame
  std::array<double, 3> sigma_rad{};   ///< angular sigma of dir (least-squares, floored at min_sigma_deg)
  std::array<std::uint32_t, 3> id{};
  std::array<int, 3> num_lines{};
};

class VanishingPointEstimator {
 public:
  explicit VanishingPointEstimator(const VpConfig& cfg = {});

  /// Lines as undistorted normalised endpoints with weights (e.g. pixel length), n <= kMaxLines.
  /// assoc[i] receives the index into out->dir of line i's VP, or -1. R_cur_prev (nullable) carries
  /// the previous frame's VPs into this frame. Returns out->num_vps.
  int estimate(const Eigen::Vector2d* uv_s, const Eigen::Vector2d* uv_e, const double* weight, int n,
               const Eigen::Matrix3d* R_cur_prev, VpResult* out, int* assoc);

  void reset() { has_prev_ = false; }

 private:
  double score(const Eigen::Matrix3d& V, int n) const;
  std::uint64_t next_random();

  VpConfig cfg_;
  double sin_thr_ = 0.0, sin2_thr_ = 0.0, robust2_ = 1.0;
  std::array<Eigen::Vector3d, kMaxLines> normal_;  // interpretation-plane normals
  std::array<Eigen::Vector3d, kMaxLines> mid_;     // unit midpoint rays
  std::array<Eigen::Vector3d, kMaxLines> tang_;    // normal x midpoint
  std::array<double, kMaxLines> w_{};
  bool has_prev_ = false;
  Eigen::Matrix3d prev_;  // previous triplet, columns = directions
  std::array<std::uint32_t, 3> prev_id_{};
  std::uint32_t next_id_ = 1;
  std::uint64_t rng_;
};

/// sin of the angle, at the segment's midpoint, between the segment (plane normal `normal`) and the
/// great circle through the midpoint ray `mid` and direction d; 1 when d is (nearly) the midpoint.
double vp_line_residual_sin(const Eigen::Vector3d& normal, const Eigen::Vector3d& mid, const Eigen::Vector3d& d);

}  // namespace plv::frontend
