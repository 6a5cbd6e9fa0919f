#include "plv/render/scene.hpp"

#include <cmath>
#include <limits>

namespace plv::render {

Hit cast_ray(const Scene& scene, const Vec3f& o, const Vec3f& d) {
  const Vec3f inv = safe_inverse(d);
  Hit best = room_exit(scene.room, o, inv);
  for (std::size_t b = 0; b < scene.boxes.size(); ++b) {
    float t = 0.0F;
    int f = 0;
    if (box_entry(scene.boxes[b], o, inv, best.t, &t, &f)) {
      best.t = t;
      best.box = static_cast<int>(b);
      best.face = f;
    }
  }
  return best;
}

namespace {

// Wrapped diffuse lighting from one direction: 0.6 + 0.4 (1 + n.L) / 2.
float lighting(const Vec3f& n) {
  const Vec3f L = Vec3f(0.4F, 0.25F, 0.88F).normalized();
  return 0.6F + 0.2F * (1.0F + n.dot(L));
}

Box solid(const Vec3f& lo, const Vec3f& hi, std::uint16_t material, float u_off = 0.0F, float v_off = 0.0F) {
  Box b;
  b.lo = lo;
  b.hi = hi;
  b.material.fill(material);
  for (int f = 0; f < 6; ++f) {
    Vec3f n = Vec3f::Zero();
    n[f / 2] = (f % 2 == 0) ? -1.0F : 1.0F;  // outward normal
    b.shade[static_cast<std::size_t>(f)] = lighting(n);
  }
  b.u_offset = u_off;
  b.v_offset = v_off;
  return b;
}

Material mat(Pattern p, float cu, float cv, float mortar, float shift, float lo, float hi, float mortar_grey,
             std::uint32_t seed) {
  Material m;
  m.pattern = p;
  m.cell_u = cu;
  m.cell_v = cv;
  m.mortar = mortar;
  m.row_shift = shift;
  m.lo = lo;
  m.hi = hi;
  m.mortar_grey = mortar_grey;
  m.seed = seed;
  return m;
}

enum : std::uint16_t { kBrick, kBlock, kFloor, kCeiling, kDoor, kWindow, kPillar, kCrate, kPoster, kTrim };

}  // namespace

Scene build_room_scene(std::uint64_t seed, const RoomSpec& spec) {
  Scene s;
  const auto sd = [seed](std::uint32_t k) {
    return static_cast<std::uint32_t>((seed * 0x9E3779B97F4A7C15ULL + k * 0xBF58476D1CE4E5B9ULL) >> 32U);
  };
  s.materials = {
      mat(Pattern::kMosaic, 0.30F, 0.12F, 0.015F, 0.5F, 80, 170, 215, sd(1)),  // brick
      mat(Pattern::kMosaic, 0.60F, 0.30F, 0.020F, 0.5F, 110, 190, 70, sd(2)),  // concrete block
      mat(Pattern::kChecker, 0.50F, 0.50F, 0.0F, 0.0F, 50, 190, 0, 0),         // floor tiles
      mat(Pattern::kMosaic, 0.60F, 0.60F, 0.040F, 0.0F, 185, 215, 90, sd(3)),  // ceiling panels
      mat(Pattern::kMosaic, 0.45F, 0.35F, 0.050F, 0.0F, 30, 55, 15, sd(4)),    // panelled door, darker than walls
      mat(Pattern::kMosaic, 0.30F, 0.25F, 0.050F, 0.0F, 200, 245, 40, sd(5)),  // window panes, dark frames
      mat(Pattern::kMosaic, 0.25F, 0.25F, 0.0F, 0.0F, 195, 240, 0, sd(8)),     // pillar, lighter than walls
      mat(Pattern::kMosaic, 0.15F, 0.15F, 0.020F, 0.0F, 70, 200, 40, sd(6)),   // crate
      mat(Pattern::kMosaic, 0.10F, 0.10F, 0.0F, 0.0F, 20, 235, 0, sd(7)),      // poster
      mat(Pattern::kChecker, 1.0F, 1.0F, 0.0F, 0.0F, 45, 45, 45, 0),           // dark trim
  };
  // The room, seen from inside: inward normals.
  s.room.lo = spec.lo;
  s.room.hi = spec.hi;
  s.room.material = {kBrick, kBrick, kBlock, kBrick, kFloor, kCeiling};
  for (int f = 0; f < 6; ++f) {
    Vec3f n = Vec3f::Zero();
    n[f / 2] = (f % 2 == 0) ? 1.0F : -1.0F;
    s.room.shade[static_cast<std::size_t>(f)] = lighting(n);
  }
  const float x0 = spec.lo.x(), x1 = spec.hi.x(), y0 = spec.lo.y(), y1 = spec.hi.y(), z1 = spec.hi.z();
  auto& b = s.boxes;
  // Pillars, floor to ceiling, along both long walls.
  for (const float px : {-4.5F, 0.0F, 4.5F})
    for (const float py : {y0 + 1.3F, y1 - 1.3F})
      b.push_back(solid(Vec3f(px - 0.2F, py - 0.2F, 0.0F), Vec3f(px + 0.2F, py + 0.2F, z1), kPillar, 0.1F, 0.0F));
  // Crates by the walls, two stacked, two low ones under the trajectory's zone.
  b.push_back(solid(Vec3f(x1 - 2.0F, y0 + 0.2F, 0.0F), Vec3f(x1 - 1.0F, y0 + 1.1F, 0.9F), kCrate));
  b.push_back(solid(Vec3f(x1 - 1.8F, y0 + 0.4F, 0.9F), Vec3f(x1 - 1.2F, y0 + 1.0F, 1.5F), kCrate, 0.05F, 0.05F));
  b.push_back(solid(Vec3f(x0 + 0.4F, y1 - 1.7F, 0.0F), Vec3f(x0 + 1.4F, y1 - 0.3F, 0.8F), kCrate));
  b.push_back(solid(Vec3f(x0 + 0.2F, -1.0F, 0.0F), Vec3f(x0 + 1.0F, 0.2F, 1.2F), kCrate, 0.07F, 0.0F));
  b.push_back(solid(Vec3f(x1 - 0.8F, 0.8F, 0.0F), Vec3f(x1 - 0.1F, 2.0F, 0.7F), kCrate));
  b.push_back(solid(Vec3f(1.5F, y1 - 0.8F, 0.0F), Vec3f(2.3F, y1 - 0.1F, 0.6F), kCrate));
  b.push_back(solid(Vec3f(-2.5F, y0 + 0.1F, 0.0F), Vec3f(-1.7F, y0 + 0.9F, 1.0F), kCrate));
  b.push_back(solid(Vec3f(-1.0F, 0.4F, 0.0F), Vec3f(-0.4F, 1.0F, 0.45F), kCrate));
  b.push_back(solid(Vec3f(1.8F, -1.4F, 0.0F), Vec3f(2.4F, -0.8F, 0.35F), kCrate, 0.03F, 0.03F));
  // Doors (6 cm proud of the wall) with dark frames.
  const float dd = 0.06F;
  b.push_back(solid(Vec3f(x1 - dd, -1.8F, 0.0F), Vec3f(x1, -0.9F, 2.1F), kDoor));
  b.push_back(solid(Vec3f(x0, 1.0F, 0.0F), Vec3f(x0 + dd, 1.9F, 2.1F), kDoor));
  b.push_back(solid(Vec3f(-5.0F, y0, 0.0F), Vec3f(-4.1F, y0 + dd, 2.1F), kDoor));
  b.push_back(solid(Vec3f(x1 - 0.03F, -1.9F, 0.0F), Vec3f(x1, -0.8F, 2.2F), kTrim));
  b.push_back(solid(Vec3f(x0, 0.9F, 0.0F), Vec3f(x0 + 0.03F, 2.0F, 2.2F), kTrim));
  b.push_back(solid(Vec3f(-5.1F, y0, 0.0F), Vec3f(-4.0F, y0 + 0.03F, 2.2F), kTrim));
  // Windows (4 cm proud).
  const float dw = 0.04F;
  for (const float wx : {-3.8F, -0.6F, 2.6F})
    b.push_back(solid(Vec3f(wx, y1 - dw, 1.0F), Vec3f(wx + 1.2F, y1, 2.2F), kWindow));
  for (const float wx : {0.8F, 2.8F}) b.push_back(solid(Vec3f(wx, y0, 1.1F), Vec3f(wx + 1.2F, y0 + dw, 2.1F), kWindow));
  // Posters (1 cm).
  b.push_back(solid(Vec3f(x0, -3.0F, 1.2F), Vec3f(x0 + 0.01F, -1.8F, 2.0F), kPoster));
  b.push_back(solid(Vec3f(x1 - 0.01F, 1.0F, 1.0F), Vec3f(x1, 2.2F, 1.8F), kPoster));
  b.push_back(solid(Vec3f(4.2F, y1 - 0.01F, 0.9F), Vec3f(5.4F, y1, 2.0F), kPoster));
  return s;
}

}  // namespace plv::render
