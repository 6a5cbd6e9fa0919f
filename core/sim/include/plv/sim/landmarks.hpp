#pragma once
// Point landmarks (paper Sec. VII-A): 200 points on the inner (r = 5 m) and outer (r = 7 m) cylinder
// walls around the circular path. Azimuths are stratified (one point per equal sector, jittered within
// it) so that every part of the loop sees landmarks; heights are uniform in [z_min, z_max].
// Deterministic for a seed; the same for every run of a study.
#include <cstdint>
#include <vector>

#include "plv/estimator/types.hpp"

namespace plv::sim {

struct LandmarkConfig {
  int num_inner = 100;          ///< points on the inner wall (paper: 200 points in total)
  int num_outer = 100;          ///< points on the outer wall
  double inner_radius_m = 5.0;  ///< paper: 5 m
  double outer_radius_m = 7.0;  ///< paper: 7 m
  double z_min_m = -1.0;        ///< wall height range (the path is at 1 m +- 0.2 m)
  double z_max_m = 3.0;
};

/// Landmark j (track id j): inner-wall points first, then outer-wall points.
std::vector<Vec3> make_landmarks(const LandmarkConfig& cfg, std::uint64_t seed);

}  // namespace plv::sim
