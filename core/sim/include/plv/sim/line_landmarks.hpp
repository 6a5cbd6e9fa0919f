#pragma once
// Line landmarks (paper Sec. VII-A): 140 segments on a square wall of side 14 m centred on the circle's
// centre (walls x = +-7 m and y = +-7 m). Per side, in stratified positions along the wall: vertical
// segments (direction z), horizontal segments along the wall (direction x or y), and a few oblique
// ones in the wall plane. Vertical and horizontal segments are structural: their direction is one of
// the three Manhattan axes of G, so they also give vanishing-point measurements; oblique ones give
// line measurements only. Deterministic for a seed; the same for every run of a study.
#include <cstdint>
#include <vector>

#include "plv/estimator/types.hpp"

namespace plv::sim {

struct LineLandmarkConfig {
  int count = 140;           ///< paper: 140 lines (spread evenly over the four sides)
  double half_side_m = 7.0;  ///< paper: a square wall of side 14 m
  double z_min_m = -1.0;     ///< wall height range, as the point walls
  double z_max_m = 3.0;
  int oblique_every = 7;      ///< every 7th segment of a side is oblique (non-structural); 0: none
  double min_length_m = 1.0;  ///< segment lengths uniform in [min, max]
  double max_length_m = 3.0;
};

/// A segment from a to b in G. manhattan_axis: 0, 1, 2 for a direction along x, y, z of G (structural
/// line, one of the three vanishing points), -1 for an oblique segment (no vanishing point).
struct LineLandmark {
  Vec3 a_in_G = Vec3::Zero();
  Vec3 b_in_G = Vec3::Zero();
  int manhattan_axis = -1;
};

/// Line landmark j has track id j.
std::vector<LineLandmark> make_line_landmarks(const LineLandmarkConfig& cfg, std::uint64_t seed);

}  // namespace plv::sim
