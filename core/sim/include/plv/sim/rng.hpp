#pragma once
// Deterministic random numbers for the simulator.
//
// std::mt19937_64's output sequence is fixed by the C++ standard, but std::normal_distribution and
// std::uniform_real_distribution are not (libstdc++, libc++ and MSVC differ). So the simulator draws
// raw 64-bit words from std::mt19937_64 and turns them into uniforms and normals itself:
//   uniform: the top 53 bits scaled by 2^-53;
//   normal:  Marsaglia's polar method with a portable natural logarithm (basic arithmetic only,
//            compiled with -ffp-contract=off), so the sequence is bit-identical on x86-64 and aarch64.
// Every independent quantity (IMU noise, pixel noise, initial error, landmarks) has its own stream,
// seeded from (seed, run, stream) through splitmix64.
#include <cstdint>
#include <random>

#include "plv/estimator/types.hpp"

namespace plv::sim {

/// The independent random streams of one Monte-Carlo run.
enum class Stream : std::uint64_t {
  kLandmarks = 1,      ///< landmark placement (depends on the seed only, not on the run)
  kInitialError = 2,   ///< initial-estimate error drawn from P0
  kImuNoise = 3,       ///< IMU white noise
  kImuBiasWalk = 4,    ///< IMU bias random walk
  kPixelNoise = 5,     ///< feature measurement noise
  kLineLandmarks = 6,  ///< line landmark placement (seed only)
  kLineNoise = 7,      ///< line endpoint measurement noise
  kVpNoise = 8,        ///< vanishing-point measurement noise
};

/// splitmix64 finaliser: a bijective 64-bit mix.
std::uint64_t splitmix64(std::uint64_t x);

/// The seed of stream `stream` in run `run` of a study seeded with `seed`.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t run, Stream stream);

/// Natural logarithm from +, -, *, / only (bit-reproducible). x must be finite and > 0.
double portable_log(double x);

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  Rng(std::uint64_t seed, std::uint64_t run, Stream stream) : engine_(stream_seed(seed, run, stream)) {}

  std::uint64_t next_u64() { return engine_(); }
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi). (Out of line, like every arithmetic here: compiled with -ffp-contract=off.)
  double uniform(double lo, double hi);
  /// Standard normal N(0, 1).
  double normal();
  /// N(0, sigma^2 I) in R^3.
  Vec3 normal3(double sigma) {
    // Evaluation order is fixed (no unsequenced calls in one expression).
    const double x = normal();
    const double y = normal();
    const double z = normal();
    return Vec3(x, y, z) * sigma;
  }
  Vec2 normal2(double sigma) {
    const double x = normal();
    const double y = normal();
    return Vec2(x, y) * sigma;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace plv::sim
