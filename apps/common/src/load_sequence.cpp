#include "plv/app/load_sequence.hpp"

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
  if (init != "gt" && init != "static") {
    std::fprintf(stderr, "%s: --init must be static or gt, not '%s'\n", program, init.c_str());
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
  if (!init_given && seq->gt.empty()) *init = "static";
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

}  // namespace plv::replay
