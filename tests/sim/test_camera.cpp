// Visibility logic of the simulated pinhole camera, and the default mount.
#include <gtest/gtest.h>

#include <cmath>

#include "plv/sim/camera.hpp"

namespace plv::sim {
namespace {

// Camera at the origin of G with identity orientation: camera coordinates = G coordinates.
const Mat3 kI = Mat3::Identity();
const Vec3 k0 = Vec3::Zero();

TEST(SimCamera, ProjectsPointsInFrontInsideTheImage) {
  const CameraConfig cam;
  const auto uv = project_if_visible(cam, kI, k0, Vec3(1.0, -0.5, 4.0));
  ASSERT_TRUE(uv.has_value());
  EXPECT_NEAR(uv->x(), 0.25, 1e-15);
  EXPECT_NEAR(uv->y(), -0.125, 1e-15);
  EXPECT_TRUE(project_if_visible(cam, kI, k0, Vec3(0.0, 0.0, 19.9)).has_value());
}

TEST(SimCamera, RejectsBehindTooCloseAndTooFar) {
  const CameraConfig cam;
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(0.0, 0.0, -5.0)).has_value());
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(0.0, 0.0, 0.0)).has_value());
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(0.0, 0.0, 0.5 * cam.min_depth_m)).has_value());
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(0.0, 0.0, 20.1)).has_value());
  // Range is the Euclidean distance, not the depth.
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(6.0, 0.0, 19.5)).has_value());
}

TEST(SimCamera, ImageBounds) {
  const CameraConfig cam;
  const double z = 5.0;
  // u = fx x/z + cx in [0, 752): x/z in [-cx/fx, (752-cx)/fx).
  const double x_left = -cam.cx / cam.fx * z;
  const double x_right = (cam.width - cam.cx) / cam.fx * z;
  EXPECT_TRUE(project_if_visible(cam, kI, k0, Vec3(x_left + 1e-9, 0.0, z)).has_value());
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(x_left - 1e-6, 0.0, z)).has_value());
  EXPECT_TRUE(project_if_visible(cam, kI, k0, Vec3(x_right - 1e-6, 0.0, z)).has_value());
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(x_right, 0.0, z)).has_value());
  const double y_bottom = (cam.height - cam.cy) / cam.fy * z;
  EXPECT_TRUE(project_if_visible(cam, kI, k0, Vec3(0.0, y_bottom - 1e-6, z)).has_value());
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(0.0, y_bottom + 1e-6, z)).has_value());
  EXPECT_FALSE(project_if_visible(cam, kI, k0, Vec3(0.0, -cam.cy / cam.fy * z - 1e-6, z)).has_value());
}

TEST(SimCamera, PoseFromMount) {
  const Extrinsics T = make_camera_mount(0.0, 0.0, 0.0, Vec3(0.1, 0.2, 0.3));
  // Base mount: optical axis = IMU x, image right = IMU -y, image down = IMU -z.
  EXPECT_LT((T.R_I_C * Vec3::UnitZ() - Vec3::UnitX()).norm(), 1e-15);
  EXPECT_LT((T.R_I_C * Vec3::UnitX() + Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((T.R_I_C * Vec3::UnitY() + Vec3::UnitZ()).norm(), 1e-15);
  const Mat3 R_G_I = so3::Exp(Vec3(0.1, -0.2, 0.3));
  const Vec3 p_I(1.0, 2.0, 3.0);
  Mat3 R_G_C;
  Vec3 p_C;
  camera_pose(T, R_G_I, p_I, R_G_C, p_C);
  EXPECT_LT((p_C - (p_I + R_G_I * Vec3(0.1, 0.2, 0.3))).norm(), 1e-15);
  EXPECT_LT((R_G_C - R_G_I * T.R_I_C).norm(), 1e-15);
  // A point 5 m ahead of the IMU (plus the lever arm) projects to the image centre.
  const auto uv = project_if_visible(CameraConfig{}, R_G_C, p_C, p_C + R_G_I * Vec3(5.0, 0.0, 0.0));
  ASSERT_TRUE(uv.has_value());
  EXPECT_LT(uv->norm(), 1e-12);
}

TEST(SimCamera, DefaultMountLooksForwardIntoTheTurn) {
  const Extrinsics T = default_camera_mount();
  const Vec3 axis = T.R_I_C * Vec3::UnitZ();  // optical axis in I
  const double deg = 3.141592653589793 / 180.0;
  EXPECT_NEAR(std::atan2(axis.y(), axis.x()), 15.0 * deg, 1e-12);  // 15 deg to the left
  EXPECT_NEAR(std::asin(-axis.z()), 5.0 * deg, 1e-12);             // 5 deg down
  EXPECT_NEAR(T.R_I_C.determinant(), 1.0, 1e-12);
  EXPECT_GT(T.p_C_in_I.norm(), 0.05);
  EXPECT_NEAR(CameraConfig{}.sigma_norm(), 1.0 / 458.0, 1e-18);
}

}  // namespace
}  // namespace plv::sim
