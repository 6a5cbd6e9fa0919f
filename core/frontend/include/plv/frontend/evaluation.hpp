#pragma once
// Geometric checks of front-end output against ground-truth camera poses, shared by the tests and
// the benchmark program. Poses are (R_G_C, p_C_in_G); image points are normalised undistorted; f
// turns normalised distances into pixels.
#include <Eigen/Core>

namespace plv::frontend::eval {

struct CamPose {
  Eigen::Matrix3d R_G_C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_C_in_G = Eigen::Vector3d::Zero();
};

/// Relative pose mapping camera-1 coordinates into camera 2: X2 = R21 X1 + t21.
void relative_pose(const CamPose& c1, const CamPose& c2, Eigen::Matrix3d* R21, Eigen::Vector3d* t21);

/// Distance [px] of x2 from the epipolar line of x1 in image 2 (t21 != 0).
double epipolar_distance_px(const Eigen::Vector2d& x1, const Eigen::Vector2d& x2, const Eigen::Matrix3d& R21,
                            const Eigen::Vector3d& t21, double f);

/// |pi(R21 x1) - x2| [px]: the residual under pure rotation (for negligible baselines).
double rotation_residual_px(const Eigen::Vector2d& x1, const Eigen::Vector2d& x2, const Eigen::Matrix3d& R21, double f);

/// Three-view line check: triangulate the 3D line from its segments in views a and c (their
/// interpretation planes), project it into view b and return the larger distance [px] of b's two
/// endpoints from it. False when the planes of a and c are within min_plane_angle_deg of each other
/// (the line is nearly in an epipolar plane and cannot be triangulated).
bool line_transfer_residual_px(const Eigen::Vector2d& a_s, const Eigen::Vector2d& a_e, const CamPose& ca,
                               const Eigen::Vector2d& b_s, const Eigen::Vector2d& b_e, const CamPose& cb,
                               const Eigen::Vector2d& c_s, const Eigen::Vector2d& c_e, const CamPose& cc, double f,
                               double min_plane_angle_deg, double* residual_px);

/// Rotation-only line check: the distance [px] (larger of the two endpoints) of segment 2 from the
/// line of segment 1 carried by R21 (the infinite homography); for negligible baselines.
double line_rotation_residual_px(const Eigen::Vector2d& s1, const Eigen::Vector2d& e1, const Eigen::Vector2d& s2,
                                 const Eigen::Vector2d& e2, const Eigen::Matrix3d& R21, double f);

/// Angle [deg] between two directions regardless of sign (VP directions are axes).
double axis_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace plv::frontend::eval
