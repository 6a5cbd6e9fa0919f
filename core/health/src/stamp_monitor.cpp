#include "plv/health/stamp_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "plv/health/time_math.hpp"

namespace plv::health {
namespace {

/// A name for the scale error, if the ratio measured / expected period is close to a power of 1000.
const char* unit_hint(double ratio) {
  const double l = std::log10(ratio);
  if (std::fabs(l + 3.0) < 0.5) return "; stamps look like microseconds (x 1e-3), expected nanoseconds";
  if (std::fabs(l + 6.0) < 0.5) return "; stamps look like milliseconds (x 1e-6), expected nanoseconds";
  if (std::fabs(l + 9.0) < 0.5) return "; stamps look like seconds (x 1e-9), expected nanoseconds";
  if (std::fabs(l - 3.0) < 0.5) return "; stamps look 1000 times too large (picoseconds?), expected nanoseconds";
  return "";
}

}  // namespace

StampMonitor::StampMonitor(const StampCheckConfig& cfg, const StampCodes& codes, Registry* reg, const char* source)
    : cfg_(cfg), codes_(codes), reg_(reg), source_(source != nullptr ? source : "") {}

bool StampMonitor::feed(TimeNs t_ns, long index) {
  if (stamps_ > 0 && t_ns <= last_t_) {
    if (reg_ != nullptr) {
      reg_->record(codes_.not_increasing, Severity::kWarning, source_, t_ns,
                   "stamp %ld (t = %.6f s) is not after the previous one (t = %.6f s): expected increasing "
                   "stamps",
                   index, ns_to_s(t_ns), ns_to_s(last_t_));
    }
    return false;
  }
  if (stamps_ == 0) {
    first_t_ = t_ns;
  } else {
    step_[fill_] = sat_sub(t_ns, last_t_);
    step_end_[fill_] = t_ns;
    step_index_[fill_] = index;
    if (++fill_ == kBlock) evaluate_block();
  }
  last_t_ = t_ns;
  ++stamps_;
  return true;
}

void StampMonitor::finish() {
  if (fill_ >= kMinBlock) evaluate_block();
  fill_ = 0;
}

void StampMonitor::evaluate_block() {
  const int n = fill_;
  fill_ = 0;
  std::copy(step_.begin(), step_.begin() + n, scratch_.begin());
  std::nth_element(scratch_.begin(), scratch_.begin() + n / 2, scratch_.begin() + n);
  const double med = static_cast<double>(scratch_[n / 2]);
  period_ns_ = med;
  if (reg_ == nullptr) return;
  const TimeNs t_block = step_end_[0];
  const double declared_ns = cfg_.rate_hz > 0.0 ? 1e9 / cfg_.rate_hz : 0.0;
  const double med_s = med * 1e-9;
  if (med_s < cfg_.min_period_s || med_s > cfg_.max_period_s) {
    units_wrong_ = true;
    const double ratio =
        declared_ns > 0.0 ? med / declared_ns : med_s / std::sqrt(cfg_.min_period_s * cfg_.max_period_s);
    reg_->record(codes_.units, Severity::kRefusal, source_, t_block,
                 "median step %.6g ns from stamp %ld: expected a period in [%.3g, %.3g] s%s%.6g ns for rate_hz "
                 "%.6g)%s",
                 med, step_index_[0], cfg_.min_period_s, cfg_.max_period_s, declared_ns > 0.0 ? " (" : "", declared_ns,
                 cfg_.rate_hz, unit_hint(ratio));
    return;  // rate and gaps are meaningless with the wrong units
  }
  if (declared_ns > 0.0 && std::fabs(declared_ns / med - 1.0) > cfg_.rate_tolerance) {
    reg_->record(codes_.rate_mismatch, Severity::kWarning, source_, t_block,
                 "measured rate %.4g Hz (median step %.6g ns from stamp %ld), declared rate_hz %.6g: differs by "
                 "more than %.0f %%; the stamps are used, the declared rate is wrong",
                 1e9 / med, med, step_index_[0], cfg_.rate_hz, 100.0 * cfg_.rate_tolerance);
  }
  const double gap_ns = cfg_.gap_periods * med;
  for (int i = 0; i < n; ++i) {
    if (static_cast<double>(step_[i]) <= gap_ns) continue;
    ++gaps_;
    reg_->record(codes_.gap, Severity::kWarning, source_, step_end_[i],
                 "gap of %.6g s before stamp %ld (t = %.6f s): expected steps up to %.3g periods of %.6g s; about "
                 "%.6g samples missing",
                 ns_to_s(step_[i]), step_index_[i], ns_to_s(step_end_[i]), cfg_.gap_periods, med_s,
                 std::round(static_cast<double>(step_[i]) / med) - 1.0);
  }
}

}  // namespace plv::health
