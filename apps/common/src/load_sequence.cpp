#include "plv/app/load_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "plv/app/sequence_checks.hpp"
#include "plv/health/report.hpp"
#include "plv/vio/variant.hpp"

namespace plv::replay {

bool check_run_options(const char* program, const std::string& variant, const std::string& init) {
  if (!plv::vio::known_variant(variant)) {
    std::fprintf(stderr, "%s: unknown variant '%s' (known: %s)\n", program, variant.c_str(),
                 plv::vio::known_variant_names());
    return false;
  }
  if (init != "gt" && init != "static" && init != "dynamic" && init != "auto") {
    std::fprintf(stderr, "%s: --init must be auto, static, dynamic or gt, not '%s'\n", program, init.c_str());
    return false;
  }
  return true;
}

bool load_sequence(const char* program, const std::string& dataset, bool init_given, std::string* init,
                   plv::drivers::euroc::EurocSequence* seq, plv::health::Registry* findings) {
  std::string err;
  if (!seq->load(dataset, &err)) {
    std::fprintf(stderr, "%s: %s\n", program, err.c_str());
    return false;
  }
  if (!init_given && *init == "gt" && seq->gt.empty()) *init = "auto";
  if (*init == "gt" && seq->gt.empty()) {
    std::fprintf(stderr, "%s: --init gt needs state_groundtruth_estimate0/data.csv in %s\n", program, dataset.c_str());
    return false;
  }
  std::unique_ptr<plv::health::Registry> local;
  if (findings == nullptr) {
    local = std::make_unique<plv::health::Registry>();
    findings = local.get();
  }
  const bool ok = check_sequence(*seq, *findings);
  const std::string text = plv::health::format_console(*findings, kLoadConsoleLines);
  if (!text.empty()) std::fprintf(stderr, "%s: load-time checks of %s:\n%s", program, dataset.c_str(), text.c_str());
  if (!ok) {
    std::fprintf(stderr, "%s: %llu refusal(s) at load time: the run does not start\n", program,
                 static_cast<unsigned long long>(findings->refusals()));
    return false;
  }
  return true;
}

bool apply_start(const char* program, double start_s, plv::drivers::euroc::EurocSequence* seq) {
  if (!(start_s >= 0.0) || !std::isfinite(start_s)) {
    std::fprintf(stderr, "%s: --start must be a finite number of seconds >= 0, not %g\n", program, start_s);
    return false;
  }
  if (start_s == 0.0 || seq->images.empty()) return true;
  const std::int64_t t0 = seq->images.front().t_ns + static_cast<std::int64_t>(std::llround(start_s * 1e9));
  auto& im = seq->images;
  im.erase(im.begin(), std::find_if(im.begin(), im.end(), [t0](const auto& e) { return e.t_ns >= t0; }));
  if (im.empty()) {
    std::fprintf(stderr, "%s: --start %g s leaves no frame (the sequence is shorter)\n", program, start_s);
    return false;
  }
  const std::int64_t t_first = im.front().t_ns;
  auto& imu = seq->imu;
  imu.erase(imu.begin(), std::find_if(imu.begin(), imu.end(), [t_first](const auto& r) { return r.t_ns >= t_first; }));
  return true;
}

}  // namespace plv::replay
