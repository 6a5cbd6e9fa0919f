#pragma once
// The filter variants of the paper's study and of the VIO system: error form and which measurements are
// fused. OpenCV-free (target plv::vio_config), so the measurement-level simulation (core/sim) uses the same
// names as the replay and the live system.
#include <string>
#include <vector>

#include "plv/estimator/state.hpp"

namespace plv::vio {

struct Variant {
  std::string name;  ///< e.g. "msckf", "plv-iekf" (used in file names)
  ErrorForm form = ErrorForm::kRightInvariant;
  bool use_lines = false;
  bool use_vps = false;
};

/// Known names: msckf / iekf (points), pl-msckf / pl-iekf (points and lines), plv-msckf / plv-iekf
/// (points, lines and VPs); "msckf" = standard error form, "iekf" = right-invariant. False if unknown.
bool variant_from_name(const std::string& name, Variant& out);

/// The names variant_from_name() knows, comma-separated.
const char* known_variant_names();

/// The same names one by one, in that order (e.g. a command line's choices).
const std::vector<std::string>& variant_names();

/// True if variant_from_name() knows name.
bool known_variant(const std::string& name);

}  // namespace plv::vio
