#pragma once
// Overflow-free time arithmetic for checks that must survive garbage stamps (INT64_MIN, INT64_MAX):
// signed overflow would be UB, so differences and offsets saturate.
#include <cmath>
#include <cstdint>
#include <limits>

#include "plv/estimator/types.hpp"

namespace plv::health {

inline TimeNs sat_sub(TimeNs a, TimeNs b) {
  TimeNs r = 0;
  if (__builtin_sub_overflow(a, b, &r)) {
    return a > b ? std::numeric_limits<TimeNs>::max() : std::numeric_limits<TimeNs>::min();
  }
  return r;
}

inline TimeNs sat_add(TimeNs a, TimeNs b) {
  TimeNs r = 0;
  if (__builtin_add_overflow(a, b, &r)) {
    return b > 0 ? std::numeric_limits<TimeNs>::max() : std::numeric_limits<TimeNs>::min();
  }
  return r;
}

/// s_to_ns for any double: NaN gives 0, out-of-range values clamp to +-9.2e18 ns.
inline TimeNs clamped_s_to_ns(double s) {
  if (!std::isfinite(s))
    return std::isnan(s) ? 0 : (s > 0 ? std::numeric_limits<TimeNs>::max() : std::numeric_limits<TimeNs>::min());
  if (s >= 9.2e9) return std::numeric_limits<TimeNs>::max();
  if (s <= -9.2e9) return std::numeric_limits<TimeNs>::min();
  return s_to_ns(s);
}

}  // namespace plv::health
