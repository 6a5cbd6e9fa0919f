#pragma once
// Basic fixed-size types; the timestamp type and its conversions come from plv/time.hpp. See
// docs/conventions.md.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "plv/time.hpp"

namespace plv {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

template <int R, int C>
using Mat = Eigen::Matrix<double, R, C>;
template <int R>
using Vec = Eigen::Matrix<double, R, 1>;

/// pi, the one spelling of it in core/ (equal to M_PI, which is not standard C++).
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

}  // namespace plv
