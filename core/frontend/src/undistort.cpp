#include "plv/frontend/undistort.hpp"

namespace plv::frontend {

void undistort_points(const CameraModel& cam, const float* px_xy, int n, Eigen::Vector2d* xn, bool* ok) {
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d px(static_cast<double>(px_xy[2 * i]), static_cast<double>(px_xy[2 * i + 1]));
    xn[i].setZero();
    ok[i] = cam.normalised_from_pixel(px, &xn[i]);
  }
}

bool undistort_segment(const CameraModel& cam, const Eigen::Vector2d& px_s, const Eigen::Vector2d& px_e,
                       Eigen::Vector2d* uv_s, Eigen::Vector2d* uv_e) {
  Eigen::Vector2d a, b;
  if (!cam.normalised_from_pixel(px_s, &a) || !cam.normalised_from_pixel(px_e, &b)) return false;
  if ((a - b).squaredNorm() < 1e-12) return false;
  *uv_s = a;
  *uv_e = b;
  return true;
}

}  // namespace plv::frontend
