#include "load_sequence.hpp"

#include <cstdio>

namespace plv::replay {

bool load_sequence(const char* program, const std::string& dataset, bool init_given, std::string* init,
                   plv::drivers::euroc::EurocSequence* seq) {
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
  return true;
}

}  // namespace plv::replay
