#include "plv/sim/line_landmarks.hpp"

#include <algorithm>
#include <cmath>

#include "plv/sim/rng.hpp"

namespace plv::sim {

std::vector<LineLandmark> make_line_landmarks(const LineLandmarkConfig& cfg, std::uint64_t seed) {
  Rng rng(seed, 0, Stream::kLineLandmarks);
  std::vector<LineLandmark> out;
  if (cfg.count <= 0) return out;
  out.reserve(static_cast<std::size_t>(cfg.count));
  const double h = cfg.half_side_m;
  // Side k: a point on the wall is corner_k + s * along_k, s in [0, 2h]; counter-clockwise sides.
  const Vec3 corner[4] = {Vec3(h, -h, 0), Vec3(h, h, 0), Vec3(-h, h, 0), Vec3(-h, -h, 0)};
  const Vec3 along[4] = {Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(1, 0, 0)};
  const int along_axis[4] = {1, 0, 1, 0};
  for (int j = 0; j < cfg.count; ++j) {
    const int side = j % 4;
    const int per_side = (cfg.count + 3 - side) / 4;  // sides get count/4 segments, the first ones the rest
    const int i = j / 4;                              // index along the side
    const int kind = cfg.oblique_every > 0 && i % cfg.oblique_every == cfg.oblique_every - 1 ? 2 : i % 2;
    LineLandmark l;
    Vec3 dir;
    if (kind == 0) {  // vertical
      dir = Vec3(0, 0, 1);
      l.manhattan_axis = 2;
    } else if (kind == 1) {  // horizontal, along the wall
      dir = along[side];
      l.manhattan_axis = along_axis[side];
    } else {  // oblique in the wall plane, 30-60 deg from the horizontal
      const double a = rng.uniform(0.5236, 1.0472);
      dir = std::cos(a) * along[side] + Vec3(0, 0, std::sin(a));
      l.manhattan_axis = -1;
    }
    // The whole segment stays on its side of the square and within the height range.
    const double len = std::min(rng.uniform(cfg.min_length_m, cfg.max_length_m), cfg.z_max_m - cfg.z_min_m);
    const double ext_s = 0.5 * len * std::abs(dir.dot(along[side]));
    const double ext_z = 0.5 * len * std::abs(dir.z());
    const double s_cell = 2.0 * h * (static_cast<double>(i) + rng.uniform(0.2, 0.8)) / static_cast<double>(per_side);
    const double s_centre = std::clamp(s_cell, ext_s, 2.0 * h - ext_s);
    const double z_centre = rng.uniform(cfg.z_min_m + ext_z, cfg.z_max_m - ext_z);
    const Vec3 c = corner[side] + s_centre * along[side] + Vec3(0, 0, z_centre);
    l.a_in_G = c - 0.5 * len * dir;
    l.b_in_G = c + 0.5 * len * dir;
    out.push_back(l);
  }
  return out;
}

}  // namespace plv::sim
