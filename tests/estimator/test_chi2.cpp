#include <gtest/gtest.h>

#include "plv/estimator/chi2.hpp"

namespace plv {
namespace {

TEST(Chi2, KnownQuantiles) {
  // Standard table values (95 %).
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841459, 1e-5);
  EXPECT_NEAR(chi2_quantile(0.95, 2), 5.991465, 1e-5);
  EXPECT_NEAR(chi2_quantile(0.95, 10), 18.307038, 1e-5);
  EXPECT_NEAR(chi2_quantile(0.95, 37), 52.192320, 1e-4);
  EXPECT_NEAR(chi2_quantile(0.5, 4), 3.356694, 1e-5);
}

TEST(Chi2, CdfInvertsQuantile) {
  for (int d = 1; d < 120; d += 7) {
    EXPECT_NEAR(chi2_cdf(chi2_quantile(0.95, d), d), 0.95, 1e-9);
  }
}

}  // namespace
}  // namespace plv
