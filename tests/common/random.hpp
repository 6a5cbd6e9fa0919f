#pragma once
// Random test data drawn without std::generate_canonical, for the tests that draw millions of values.
//
// Why: libstdc++'s std::uniform_real_distribution, std::normal_distribution and the distributions built
// on them call std::generate_canonical for every draw, and it computes log2 of the engine's range in
// long double at run time unless the compiler folds the two logl calls (GCC does, Clang does not). On
// aarch64 long double is a 128-bit type done in software, so a Clang-built test under qemu-aarch64
// spent 62 s drawing the 10.8 M noise values of test_image_monitor.cpp's frames (1.7 s built by GCC).
// These draw from the engine's integer output directly.
#include <cmath>
#include <cstdint>
#include <limits>

namespace plv::test {

/// Uniform in [0, 1) with 53 random bits, from a 32-bit (std::mt19937) or 64-bit (std::mt19937_64) engine.
template <class Engine>
double uniform01(Engine& g) {
  static_assert(Engine::min() == 0, "an engine whose output starts at 0");
  constexpr double kTwoTo53 = 9007199254740992.0;
  if constexpr (Engine::max() == std::numeric_limits<std::uint64_t>::max()) {
    return static_cast<double>(static_cast<std::uint64_t>(g()) >> 11) / kTwoTo53;
  } else {
    static_assert(Engine::max() == std::numeric_limits<std::uint32_t>::max(), "a 32- or 64-bit engine");
    const std::uint64_t a = static_cast<std::uint32_t>(g()) >> 5;  // 27 bits
    const std::uint64_t b = static_cast<std::uint32_t>(g()) >> 6;  // 26 bits
    return static_cast<double>((a << 26) | b) / kTwoTo53;
  }
}

/// Normal(mean, sigma) by Marsaglia's polar method; each accepted pair gives two draws.
class NormalDistribution {
 public:
  explicit NormalDistribution(double mean = 0.0, double sigma = 1.0) : mean_(mean), sigma_(sigma) {}

  template <class Engine>
  double operator()(Engine& g) {
    if (has_spare_) {
      has_spare_ = false;
      return mean_ + sigma_ * spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = 2.0 * uniform01(g) - 1.0;
      v = 2.0 * uniform01(g) - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return mean_ + sigma_ * u * f;
  }

 private:
  double mean_, sigma_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace plv::test
