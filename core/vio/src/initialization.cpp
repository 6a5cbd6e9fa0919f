#include "initialization.hpp"

#include <cstring>

namespace plv::vio {

void InitCounts::refusal(const char* reason) {
  for (int i = 0; i < n_; ++i) {
    if (reason_[i] == reason || std::strcmp(reason_[i], reason) == 0) {
      ++count_[i];
      return;
    }
  }
  if (n_ == kCapacity) {
    ++other_;
    return;
  }
  reason_[n_] = reason;
  count_[n_] = 1;
  ++n_;
}

std::vector<std::pair<std::string, std::uint64_t>> InitCounts::refusals() const {
  std::vector<std::pair<std::string, std::uint64_t>> r;
  for (int i = 0; i < n_; ++i) r.emplace_back(reason_[i], count_[i]);
  if (other_ > 0) r.emplace_back("other", other_);
  return r;
}

DynamicStart::DynamicStart(const FilterConfig& filter) : di_(std::make_unique<plv::init::DynamicInitializer>(filter)) {}

void DynamicStart::add_frame(std::int64_t t_ns, const PointObservation* obs, int n) {
  if (t_first_ns_ == 0) t_first_ns_ = t_ns;
  di_->add_frame(t_ns, obs, n);
}

bool DynamicStart::try_start(std::int64_t t_ns, InitCounts* counts, plv::init::DynamicInitResult* out) {
  // Before a full window of frames has been seen the answer is kNotEnoughData by construction: not an
  // attempt (the window length is the initializer's, docs/init.md).
  if (t_first_ns_ == 0 || ns_to_s(t_ns - t_first_ns_) < di_->config().window_s) return false;
  counts->attempt();
  *out = di_->try_initialize(t_ns);
  if (out->status == plv::init::DynamicInitStatus::kOk) return true;
  counts->refusal(plv::init::to_string(out->status));
  return false;
}

void DynamicStart::reset() {
  di_->reset();
  t_first_ns_ = 0;
}

}  // namespace plv::vio
