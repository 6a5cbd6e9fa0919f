#pragma once
// The rendered world: a room (an axis-aligned box seen from inside) and axis-aligned solid boxes in it
// (pillars, crates, doors, windows and posters are thin boxes on the walls). Every face of every box
// has a material and a lighting factor; a face's texture coordinates are its two in-plane world axes
// (plus the box's offsets), so patterns are metric and continuous across aligned faces.
//
// Faces: f = 2 a + s for axis a (x, y, z) and side s (0 at the box's low bound, 1 at its high bound).
// Surfaces: the room's face f is surface f; face f of boxes[b] is surface 6 (b + 1) + f.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "plv/render/material.hpp"

namespace plv::render {

using Vec3f = Eigen::Vector3f;

struct Box {
  Vec3f lo = Vec3f::Zero(), hi = Vec3f::Ones();
  std::array<std::uint16_t, 6> material{0, 0, 0, 0, 0, 0};  ///< per face, index into Scene::materials
  std::array<float, 6> shade{1, 1, 1, 1, 1, 1};             ///< per-face lighting factor
  float u_offset = 0.0F, v_offset = 0.0F;                   ///< texture offsets [m]
};

struct Scene {
  Box room;                ///< seen from inside
  std::vector<Box> boxes;  ///< solids inside the room (at most kMaxBoxes)
  std::vector<Material> materials;

  static constexpr int kMaxBoxes = 64;
};

struct Hit {
  float t = 0.0F;  ///< ray parameter: point = o + t d
  int box = -1;    ///< -1: the room
  int face = 0;    ///< 2 axis + side
  int surface() const { return 6 * (box + 1) + face; }
};

/// The in-plane texture axes (u, v) of a face with normal axis a: x -> (y, z), y -> (x, z), z -> (x, y).
inline void texture_axes(int axis, int* ua, int* va) {
  *ua = axis == 0 ? 1 : 0;
  *va = axis == 2 ? 1 : 2;
}

/// Componentwise 1 / d, with zero components mapped to a huge finite value of the right sign.
inline Vec3f safe_inverse(const Vec3f& d) {
  Vec3f inv;
  for (int a = 0; a < 3; ++a) {
    const float x = d[a];
    if (std::abs(x) > 1e-20F)
      inv[a] = 1.0F / x;
    else
      inv[a] = std::signbit(x) ? -1e20F : 1e20F;
  }
  return inv;
}

/// Where a ray from o (inside the room) leaves it, given inv_d = safe_inverse(d).
inline Hit room_exit(const Box& room, const Vec3f& o, const Vec3f& inv_d) {
  Hit h;
  h.t = std::numeric_limits<float>::max();
  for (int a = 0; a < 3; ++a) {
    if (inv_d[a] > 0.0F) {
      const float t = (room.hi[a] - o[a]) * inv_d[a];
      if (t < h.t) {
        h.t = t;
        h.face = 2 * a + 1;
      }
    } else {
      const float t = (room.lo[a] - o[a]) * inv_d[a];
      if (t < h.t) {
        h.t = t;
        h.face = 2 * a;
      }
    }
  }
  return h;
}

/// Entry of the ray o + t d (t > 0) into a solid box, given inv_d = 1 / d componentwise (signed
/// infinities allowed). True, with *t and *face, if it enters at 0 < t < t_max. A ray starting inside
/// the box does not hit it (its entry is behind).
inline bool box_entry(const Box& box, const Vec3f& o, const Vec3f& inv_d, float t_max, float* t, int* face) {
  float t_near = -std::numeric_limits<float>::max();
  float t_far = std::numeric_limits<float>::max();
  int near_face = 0;
  for (int a = 0; a < 3; ++a) {
    float t0 = (box.lo[a] - o[a]) * inv_d[a];
    float t1 = (box.hi[a] - o[a]) * inv_d[a];
    int f = 2 * a;  // entering through the low face when moving towards +a
    if (inv_d[a] < 0.0F) {
      const float s = t0;
      t0 = t1;
      t1 = s;
      f = 2 * a + 1;
    }
    if (t0 > t_near) {
      t_near = t0;
      near_face = f;
    }
    if (t1 < t_far) t_far = t1;
  }
  if (!(t_near <= t_far) || !(t_near > 0.0F) || !(t_near < t_max)) return false;
  *t = t_near;
  *face = near_face;
  return true;
}

/// The nearest surface along the ray, testing every box (the reference the renderer's culled caster
/// must agree with).
Hit cast_ray(const Scene& scene, const Vec3f& o, const Vec3f& d);

/// Extents of the default room and the region its trajectory stays in.
struct RoomSpec {
  Vec3f lo = Vec3f(-7.0F, -4.5F, 0.0F);
  Vec3f hi = Vec3f(7.0F, 4.5F, 3.2F);
  /// No box reaches into |x| < free_x, |y| < free_y above z = free_z_floor (the trajectory's zone).
  float free_x = 3.6F, free_y = 2.4F, free_z_floor = 0.5F;
};

/// The default scene: brick and block walls, tiled floor, panelled ceiling, doors, windows, posters,
/// six pillars and crates. Geometry is fixed; `seed` varies the mosaic textures.
Scene build_room_scene(std::uint64_t seed, const RoomSpec& spec = {});

}  // namespace plv::render
