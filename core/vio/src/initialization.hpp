#pragma once
// The start-up bookkeeping of the engine (docs/init.md, "In the engine"): the dynamic initializer
// (core/init) fed while the filter is not running, and the counts of attempts and refusals by reason of
// every initializer the engine tries (static, dynamic, ground truth). The engine keeps the static
// initializer's buffering and its byte-identical start; this class owns the dynamic one and the counters.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plv/estimator/config.hpp"
#include "plv/estimator/imu.hpp"
#include "plv/estimator/point_tracks.hpp"
#include "plv/init/dynamic_init.hpp"

namespace plv::vio {

/// Attempts and refusals by reason (reasons are the initializers' static to_string names). Fixed
/// capacity, allocation-free; a reason beyond the capacity is counted under "other".
class InitCounts {
 public:
  void attempt() { ++attempts_; }
  void refusal(const char* reason);
  std::uint64_t attempts() const { return attempts_; }
  std::vector<std::pair<std::string, std::uint64_t>> refusals() const;

 private:
  static constexpr int kCapacity = 24;
  std::array<const char*, kCapacity> reason_{};
  std::array<std::uint64_t, kCapacity> count_{};
  int n_ = 0;
  std::uint64_t attempts_ = 0, other_ = 0;
};

/// The dynamic initializer as the engine drives it: every IMU sample and frame before the start, one
/// try per frame once the window can be full.
class DynamicStart {
 public:
  explicit DynamicStart(const FilterConfig& filter);
  void add_imu(const ImuSample& s) { di_->add_imu(s); }
  void add_frame(std::int64_t t_ns, const PointObservation* obs, int n);
  /// One attempt at the newest frame t_ns (counted in *counts); true and *out on success.
  bool try_start(std::int64_t t_ns, InitCounts* counts, plv::init::DynamicInitResult* out);
  /// Forget the buffered window (a new start after a reset).
  void reset();

 private:
  std::unique_ptr<plv::init::DynamicInitializer> di_;
  std::int64_t t_first_ns_ = 0;  ///< first frame since construction / reset
};

}  // namespace plv::vio
