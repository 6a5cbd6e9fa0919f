#include "plv/init/gravity_alignment.hpp"

#include <cmath>

#include "plv/estimator/so3.hpp"

namespace plv::init {

Mat3 gravity_alignment(const Vec3& dir_in_I, const Vec3& dir_in_G) {
  const Vec3& a = dir_in_I;
  const Vec3& b = dir_in_G;
  const Vec3 v = a.cross(b);
  const double c = a.dot(b);
  if (c > -1.0 + 1e-9) {
    const Mat3 V = so3::hat(v);
    return Mat3::Identity() + V + V * V / (1.0 + c);
  }
  const Vec3 e = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = a.cross(e).normalized();
  return 2.0 * u * u.transpose() - Mat3::Identity();
}

}  // namespace plv::init
