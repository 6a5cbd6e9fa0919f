#include "plv/camera/euroc_cam0.hpp"

#include <Eigen/SVD>

namespace plv {

CameraModel euroc_cam0() {
  CameraModel c;
  c.width = 752;
  c.height = 480;
  c.fx = 458.654;
  c.fy = 457.296;
  c.cx = 367.215;
  c.cy = 248.375;
  c.distortion = Distortion::kRadialTangential;
  c.coeffs = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};  // k1 k2 (radial), p1 p2 (tangential)
  // T_BS of mav0/cam0/sensor.yaml (row-major 4x4, camera to body = IMU).
  c.R_I_C << 0.0148655429818, -0.999880929698, 0.00414029679422,  //
      0.999557249008, 0.0149672133247, 0.025715529948,            //
      -0.0257744366974, 0.00375618835797, 0.999660727178;
  // The printed matrix is orthonormal to ~1e-12 only; use the nearest rotation (as the front end's
  // sensor.yaml reader does), so R_G_C stays a rotation.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(c.R_I_C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  c.R_I_C = svd.matrixU() * svd.matrixV().transpose();
  c.p_C_in_I = Eigen::Vector3d(-0.0216401454975, -0.064676986768, 0.00981073058949);
  return c;
}

}  // namespace plv
