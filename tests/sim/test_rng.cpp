// Deterministic, portable random numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "plv/sim/rng.hpp"

namespace plv::sim {
namespace {

TEST(SimRng, PortableLogMatchesStdLog) {
  for (double x : {1e-300, 1e-12, 0.001, 0.3, 0.5, 0.7071, 0.70710678118654752440, 0.9999999, 1.0, 1.0000001, 1.5, 2.0,
                   3.14159, 1e6, 1e300}) {
    EXPECT_NEAR(portable_log(x), std::log(x), 4e-16 * std::max(1.0, std::abs(std::log(x)))) << x;
  }
  EXPECT_EQ(portable_log(1.0), 0.0);
}

TEST(SimRng, UniformInRangeAndNormalMoments) {
  Rng rng(7);
  double mean = 0.0, var = 0.0, kurt = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  for (int i = 0; i < kN; ++i) {
    const double x = rng.normal();
    mean += x;
    var += x * x;
    kurt += x * x * x * x;
  }
  mean /= kN;
  var /= kN;
  kurt /= kN;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.015);
  EXPECT_NEAR(kurt, 3.0, 0.1);
}

TEST(SimRng, StreamsAreDistinctAndReproducible) {
  Rng a(5, 3, Stream::kImuNoise), b(5, 3, Stream::kImuNoise), c(5, 3, Stream::kPixelNoise), d(5, 4, Stream::kImuNoise);
  const std::uint64_t xa = a.next_u64();
  EXPECT_EQ(xa, b.next_u64());
  EXPECT_NE(xa, c.next_u64());
  EXPECT_NE(xa, d.next_u64());
  EXPECT_NE(stream_seed(1, 2, Stream::kLandmarks), stream_seed(2, 1, Stream::kLandmarks));
}

// Golden values: the normal sequence must be bit-identical on every platform and standard library
// (the suite also runs on aarch64 under qemu).
TEST(SimRng, GoldenNormalSequence) {
  Rng rng(42);
  const double golden[6] = {0x1.4b37d0b4daa8fp+0,  0x1.68f438d8aec29p-1, 0x1.978762f4a05dcp-2,
                            -0x1.25efc127557c4p-1, 0x1.1e599fb914974p+0, -0x1.e81c87dfcf307p+0};
  for (double g : golden) EXPECT_EQ(rng.normal(), g);
  Rng s(1, 0, Stream::kImuNoise);
  EXPECT_EQ(s.next_u64(), 11655183208224950231ULL);
}

}  // namespace
}  // namespace plv::sim
