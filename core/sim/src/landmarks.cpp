#include "plv/sim/landmarks.hpp"

#include <cmath>

#include "plv/sim/rng.hpp"

namespace plv::sim {

std::vector<Vec3> make_landmarks(const LandmarkConfig& cfg, std::uint64_t seed) {
  constexpr double kTwoPi = 6.283185307179586476925;
  Rng rng(seed, 0, Stream::kLandmarks);
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(cfg.num_inner) + static_cast<std::size_t>(cfg.num_outer));
  const auto wall = [&](int n, double radius) {
    for (int i = 0; i < n; ++i) {
      const double az = kTwoPi * (static_cast<double>(i) + rng.uniform()) / static_cast<double>(n);
      const double z = rng.uniform(cfg.z_min_m, cfg.z_max_m);
      out.emplace_back(radius * std::cos(az), radius * std::sin(az), z);
    }
  };
  wall(cfg.num_inner, cfg.inner_radius_m);
  wall(cfg.num_outer, cfg.outer_radius_m);
  return out;
}

}  // namespace plv::sim
