#pragma once
// Chi-square quantiles for Mahalanobis gating, computed (not tabulated from elsewhere) from the
// regularised incomplete gamma function.

namespace plv {

/// P(X <= x) for X ~ chi2(dof).
double chi2_cdf(double x, int dof);

/// The p-quantile of chi2(dof), p in (0, 1), dof >= 1.
double chi2_quantile(double p, int dof);

}  // namespace plv
