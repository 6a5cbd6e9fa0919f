#include "plv/vio/variant.hpp"

namespace plv::vio {

bool variant_from_name(const std::string& name, Variant& out) {
  std::string base = name;
  bool lines = false, vps = false;
  if (base.rfind("plv-", 0) == 0) {
    lines = vps = true;
    base = base.substr(4);
  } else if (base.rfind("pl-", 0) == 0) {
    lines = true;
    base = base.substr(3);
  }
  if (base != "msckf" && base != "iekf") return false;
  out = Variant{name, base == "msckf" ? ErrorForm::kStandard : ErrorForm::kRightInvariant, lines, vps};
  return true;
}

const char* known_variant_names() { return "msckf, iekf, pl-msckf, pl-iekf, plv-msckf, plv-iekf"; }

const std::vector<std::string>& variant_names() {
  static const std::vector<std::string> names = {"msckf", "iekf", "pl-msckf", "pl-iekf", "plv-msckf", "plv-iekf"};
  return names;
}

bool known_variant(const std::string& name) {
  Variant v;
  return variant_from_name(name, v);
}

}  // namespace plv::vio
