#pragma once
// Basic fixed-size types and the project's one clock. See docs/conventions.md.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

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

/// Timestamps are int64 nanoseconds of the sensor clock "plv time": on the robot the host
/// CLOCK_MONOTONIC; in replay and simulation the dataset's own time base.
using TimeNs = std::int64_t;

/// pi, the one spelling of it in core/ (equal to M_PI, which is not standard C++).
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

inline constexpr double kNsToS = 1e-9;
inline constexpr double ns_to_s(TimeNs t) { return static_cast<double>(t) * kNsToS; }
inline constexpr TimeNs s_to_ns(double s) { return static_cast<TimeNs>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }

}  // namespace plv
