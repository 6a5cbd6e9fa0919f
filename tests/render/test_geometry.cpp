// Ray casting, occlusion, culling and the projection of known 3-D edges onto the distorted image.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "plv/camera/euroc_cam0.hpp"
#include "plv/render/renderer.hpp"
#include "plv/render/scene.hpp"

namespace plv::render {
namespace {

Box box(Vec3f lo, Vec3f hi, std::uint16_t material = 0) {
  Box b;
  b.lo = lo;
  b.hi = hi;
  b.material.fill(material);
  return b;
}

Scene two_box_scene() {
  Scene s;
  s.room = box(Vec3f(-10, -10, -10), Vec3f(10, 10, 10));
  s.materials = {uniform_material(200.0F), uniform_material(40.0F), uniform_material(120.0F)};
  s.boxes.push_back(box(Vec3f(5, -1, -1), Vec3f(6, 1, 1), 1));                 // far
  s.boxes.push_back(box(Vec3f(2, -0.2F, -0.2F), Vec3f(2.5F, 0.2F, 0.2F), 2));  // near, in front of it
  return s;
}

TEST(RenderGeometry, BoxEntryFaceAndDistance) {
  const Box b = box(Vec3f(2, -1, -1), Vec3f(3, 1, 1));
  float t = 0;
  int face = -1;
  const Vec3f o(0, 0, 0);
  ASSERT_TRUE(box_entry(b, o, safe_inverse(Vec3f(1, 0, 0)), 1e9F, &t, &face));
  EXPECT_FLOAT_EQ(t, 2.0F);
  EXPECT_EQ(face, 0);  // low x face
  // From the other side: the high x face.
  ASSERT_TRUE(box_entry(b, Vec3f(5, 0.5F, 0), safe_inverse(Vec3f(-2, 0, 0)), 1e9F, &t, &face));
  EXPECT_FLOAT_EQ(t, 1.0F);
  EXPECT_EQ(face, 1);
  // Diagonal ray entering through the low y face.
  ASSERT_TRUE(box_entry(b, Vec3f(2.5F, -3, 0), safe_inverse(Vec3f(0, 1, 0.1F)), 1e9F, &t, &face));
  EXPECT_FLOAT_EQ(t, 2.0F);
  EXPECT_EQ(face, 2);
  // Misses: pointing away, passing beside, behind t_max, starting inside.
  EXPECT_FALSE(box_entry(b, o, safe_inverse(Vec3f(-1, 0, 0)), 1e9F, &t, &face));
  EXPECT_FALSE(box_entry(b, o, safe_inverse(Vec3f(1, 0.6F, 0)), 1e9F, &t, &face));
  EXPECT_FALSE(box_entry(b, o, safe_inverse(Vec3f(1, 0, 0)), 1.5F, &t, &face));
  EXPECT_FALSE(box_entry(b, Vec3f(2.5F, 0, 0), safe_inverse(Vec3f(1, 0, 0)), 1e9F, &t, &face));
}

TEST(RenderGeometry, RoomExitFace) {
  Box room = box(Vec3f(-7, -4.5F, 0), Vec3f(7, 4.5F, 3.2F));
  const Vec3f o(1, 1, 1.5F);
  Hit h = room_exit(room, o, safe_inverse(Vec3f(0, 0, -1)));
  EXPECT_EQ(h.face, 4);  // floor
  EXPECT_FLOAT_EQ(h.t, 1.5F);
  h = room_exit(room, o, safe_inverse(Vec3f(1, 0.1F, 0)));
  EXPECT_EQ(h.face, 1);  // x = +7 wall
  EXPECT_FLOAT_EQ(h.t, 6.0F);
  h = room_exit(room, o, safe_inverse(Vec3f(-0.1F, -1, 0.05F)));
  EXPECT_EQ(h.face, 2);  // y = -4.5 wall
  EXPECT_NEAR(h.t, 5.5F, 1e-5F);
}

TEST(RenderGeometry, NearerBoxOccludesWhateverTheOrder) {
  Scene s = two_box_scene();
  Hit h = cast_ray(s, Vec3f(0, 0, 0), Vec3f(1, 0, 0));
  EXPECT_EQ(h.box, 1);
  EXPECT_FLOAT_EQ(h.t, 2.0F);
  std::swap(s.boxes[0], s.boxes[1]);
  h = cast_ray(s, Vec3f(0, 0, 0), Vec3f(1, 0, 0));
  EXPECT_EQ(h.box, 0);
  EXPECT_FLOAT_EQ(h.t, 2.0F);
  // Beside the near box: the far one; beside both: the room's wall.
  h = cast_ray(s, Vec3f(0, 0, 0), Vec3f(1, 0.15F, 0));
  EXPECT_EQ(h.box, 1);
  EXPECT_FLOAT_EQ(h.t, 5.0F);
  h = cast_ray(s, Vec3f(0, 0, 0), Vec3f(1, 0.5F, 0));
  EXPECT_EQ(h.box, -1);
  EXPECT_EQ(h.face, 1);
}

// The camera looking along +x of G (x right = -y_G, y down = -z_G).
Mat3 looking_along_x() {
  Mat3 R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

std::vector<std::uint8_t> render_once(const Renderer& r, const Mat3& R, const Vec3& p, std::uint64_t frame = 0) {
  Workspace ws = r.make_workspace();
  std::vector<std::uint8_t> img(static_cast<std::size_t>(r.camera().width) * r.camera().height);
  r.render(R, p, frame, ws, img.data());
  return img;
}

TEST(RenderGeometry, RenderedOcclusion) {
  RenderOptions opt;
  opt.pixel_noise_sigma = 0.0F;
  const Renderer r(euroc_cam0(), two_box_scene(), opt);
  ASSERT_TRUE(r.ok()) << r.error();
  const std::vector<std::uint8_t> img = render_once(r, looking_along_x(), Vec3::Zero());
  const CameraModel& c = r.camera();
  const auto at = [&](const Vec3& p_C) {
    Vec2 px;
    EXPECT_TRUE(c.pixel_from_point(p_C, &px));
    return img[static_cast<std::size_t>(std::lround(px.y())) * c.width + std::lround(px.x())];
  };
  EXPECT_EQ(at(Vec3(0, 0, 1)), 120);   // the near box, in front of the far one
  EXPECT_EQ(at(Vec3(0.8, 0, 5)), 40);  // the far box beside the near one
  EXPECT_EQ(at(Vec3(0, 0.8, 5)), 40);
  EXPECT_EQ(at(Vec3(0.6, 0.6, 1)), 200);  // the wall
}

// Sub-pixel location of a dark/bright step along a row (dir = 0) or column (dir = 1) of a noise-free
// image: bright b outside, dark d inside, the step between lo and hi (the dark side at hi).
double step_location(const std::vector<std::uint8_t>& img, int width, int line, int lo, int hi, int dir, double b,
                     double d) {
  double covered = 0.0;
  for (int k = lo; k <= hi; ++k) {
    const int u = dir == 0 ? k : line, v = dir == 0 ? line : k;
    covered += (b - img[static_cast<std::size_t>(v) * width + u]) / (b - d);
  }
  return hi + 0.5 - covered;  // pixel k covers [k - 0.5, k + 0.5]
}

// Where a 3-D segment a + s (b - a) projects onto image row v (dir 0: returns u) or column u (dir 1:
// returns v), by bisection on s.
double cross_line(const std::function<Vec2(const Vec3&)>& project, const Vec3& a, const Vec3& b, double line, int dir) {
  double s0 = 0, s1 = 1;
  const double f0 = project(a)[1 - dir] - line;
  for (int it = 0; it < 100; ++it) {
    const double sm = 0.5 * (s0 + s1);
    const double fm = project(a + sm * (b - a))[1 - dir] - line;
    if ((fm > 0) == (f0 > 0))
      s0 = sm;
    else
      s1 = sm;
  }
  return project(a + 0.5 * (s0 + s1) * (b - a))[dir];
}

TEST(RenderGeometry, KnownEdgesLandOnTheirDistortedPixels) {
  // A dark box whose corner is far out in the image (strong distortion), seen along +x.
  Scene s;
  s.room = box(Vec3f(-10, -10, -10), Vec3f(10, 10, 10));
  s.materials = {uniform_material(200.0F), uniform_material(40.0F)};
  s.boxes.push_back(box(Vec3f(3, -0.5F, -0.4F), Vec3f(3.5F, 1.8F, 1.05F), 1));
  RenderOptions opt;
  opt.pixel_noise_sigma = 0.0F;
  const CameraModel cam = euroc_cam0();
  const Renderer r(cam, s, opt);
  ASSERT_TRUE(r.ok());
  const Mat3 R = looking_along_x();
  const std::vector<std::uint8_t> img = render_once(r, R, Vec3::Zero());
  const auto project = [&](const Vec3& p_G) {
    Vec2 px;
    EXPECT_TRUE(cam.pixel_from_point(R.transpose() * p_G, &px));
    return px;
  };
  // The corner (3, 1.8, 1.05) is at normalised (-0.6, -0.35): distortion moves it by tens of pixels.
  const Vec2 corner = project(Vec3(3, 1.8, 1.05));
  const Vec2 pinhole(cam.fx * -0.6 + cam.cx, cam.fy * -0.35 + cam.cy);
  EXPECT_GT((corner - pinhole).norm(), 20.0);
  // The vertical edge y = 1.8 on rows below the corner, the horizontal edge z = 1.05 on columns to its
  // right: the rendered step is within 0.3 px of the projected edge.
  for (const int dv : {8, 20, 40}) {
    const int v = static_cast<int>(std::lround(corner.y())) + dv;
    const double u_edge = cross_line(project, Vec3(3, 1.8, 1.05), Vec3(3, 1.8, -0.4), v, 0);
    const int u0 = static_cast<int>(std::floor(u_edge));
    const double u_img = step_location(img, cam.width, v, u0 - 4, u0 + 5, 0, 200, 40);
    EXPECT_NEAR(u_img, u_edge, 0.3) << "row " << v;
  }
  for (const int du : {8, 20, 40}) {
    const int u = static_cast<int>(std::lround(corner.x())) + du;
    const double v_edge = cross_line(project, Vec3(3, 1.8, 1.05), Vec3(3, -0.5, 1.05), u, 1);
    const int v0 = static_cast<int>(std::floor(v_edge));
    const double v_img = step_location(img, cam.width, u, v0 - 4, v0 + 5, 1, 200, 40);
    EXPECT_NEAR(v_img, v_edge, 0.3) << "column " << u;
  }
}

TEST(RenderGeometry, CullingGivesTheSameImageAsTestingEveryBox) {
  RenderOptions on, off;
  off.culling = false;
  const Scene scene = build_room_scene(3);
  const Renderer a(euroc_cam0(), scene, on), b(euroc_cam0(), scene, off);
  ASSERT_TRUE(a.ok() && b.ok());
  // Poses in the free zone looking in several directions, some next to boxes that straddle the
  // camera plane.
  for (int k = 0; k < 3; ++k) {
    const double yaw = 1.7 * k;
    Mat3 Rz;
    Rz << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
    const Vec3 p(-2.5 + 1.6 * k, 2.0 - 1.3 * k, 1.2 + 0.1 * k);
    EXPECT_EQ(render_once(a, Rz * looking_along_x(), p, k), render_once(b, Rz * looking_along_x(), p, k)) << k;
  }
}

TEST(RenderGeometry, RejectsBadScenes) {
  Scene s = two_box_scene();
  s.boxes[0].material[3] = 7;
  const Renderer r(euroc_cam0(), s);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("material 7"), std::string::npos) << r.error();
  Scene many = two_box_scene();
  many.boxes.resize(Scene::kMaxBoxes + 1, many.boxes[0]);
  const Renderer r2(euroc_cam0(), many);
  EXPECT_FALSE(r2.ok());
  EXPECT_NE(r2.error().find("boxes"), std::string::npos) << r2.error();
}

TEST(RenderGeometry, UndistortInvertsDistortAndEveryEurocPixelHasARay) {
  const CameraModel c = euroc_cam0();
  for (int v = 0; v < c.height; v += 37)
    for (int u = 0; u < c.width; u += 41) {
      Vec2 xn;
      Mat2 J;
      ASSERT_TRUE(c.normalised_from_pixel_newton(Vec2(u, v), &xn, &J)) << u << "," << v;
      EXPECT_NEAR((c.pixel_from_normalised_radtan(xn) - Vec2(u, v)).norm(), 0.0, 1e-8);
      // J is d xn / d px: check with a finite difference.
      Vec2 xh;
      ASSERT_TRUE(c.normalised_from_pixel_newton(Vec2(u + 1e-3, v), &xh));
      EXPECT_NEAR(((xh - xn) / 1e-3 - J.col(0)).norm(), 0.0, 1e-6);
    }
  const Renderer r(c, build_room_scene(1));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.invalid_pixels(), 0);
}

TEST(RenderGeometry, FilteredTextureIsTheAreaMean) {
  Material m;
  m.pattern = Pattern::kChecker;
  m.cell_u = m.cell_v = 1.0F;
  m.lo = 0;
  m.hi = 100;
  // A point sample, a footprint across one vertical boundary (half and half), one across a corner.
  EXPECT_FLOAT_EQ(m.filtered(0.5F, 0.5F, 0.0F, 0.0F), 0.0F);
  EXPECT_FLOAT_EQ(m.filtered(1.5F, 0.5F, 0.0F, 0.0F), 100.0F);
  EXPECT_NEAR(m.filtered(1.0F, 0.5F, 0.2F, 0.2F), 50.0F, 1e-3F);
  EXPECT_NEAR(m.filtered(1.1F, 0.5F, 0.2F, 0.2F), 75.0F, 1e-3F);
  EXPECT_NEAR(m.filtered(1.0F, 1.0F, 0.2F, 0.2F), 50.0F, 1e-3F);
  // Bricks with mortar: a footprint over a joint mixes mortar and brick by area.
  Material b;
  b.cell_u = 0.3F;
  b.cell_v = 0.1F;
  b.mortar = 0.02F;
  b.lo = b.hi = 100;
  b.mortar_grey = 200;
  EXPECT_FLOAT_EQ(b.filtered(0.15F, 0.06F, 0.01F, 0.01F), 100.0F);
  EXPECT_NEAR(b.filtered(0.15F, 0.1F, 0.01F, 0.01F), 150.0F, 1e-2F);  // v in [0.09, 0.11]: half mortar
  // A footprint wider than a cell is the mean.
  EXPECT_FLOAT_EQ(b.filtered(0.15F, 0.06F, 0.2F, 0.01F), b.mean_grey());
}

}  // namespace
}  // namespace plv::render

namespace plv::render {
namespace {

TEST(RenderGeometry, DefaultSceneLeavesTheTrajectoryZoneFree) {
  const RoomSpec spec;
  const Scene s = build_room_scene(1, spec);
  ASSERT_LE(s.boxes.size(), static_cast<std::size_t>(Scene::kMaxBoxes));
  for (std::size_t b = 0; b < s.boxes.size(); ++b) {
    const Box& x = s.boxes[b];
    const bool outside_xy =
        x.lo.x() >= spec.free_x || x.hi.x() <= -spec.free_x || x.lo.y() >= spec.free_y || x.hi.y() <= -spec.free_y;
    EXPECT_TRUE(outside_xy || x.hi.z() <= spec.free_z_floor) << "box " << b;
    for (int a = 0; a < 3; ++a) {
      EXPECT_LT(x.lo[a], x.hi[a]) << "box " << b;
      EXPECT_GE(x.lo[a], spec.lo[a]) << "box " << b;
      EXPECT_LE(x.hi[a], spec.hi[a]) << "box " << b;
    }
  }
}

}  // namespace
}  // namespace plv::render
