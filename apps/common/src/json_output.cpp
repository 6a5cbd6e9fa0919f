#include "plv/app/json_output.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace plv::app {

Json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return std::strtod(b, nullptr);
}

Json json_time_s(double t_s) {
  if (!std::isfinite(t_s)) return nullptr;
  return t_s;
}

bool write_json_file(const std::string& path, const Json& j, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    if (error) *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  // Strings are escaped by nlohmann; invalid UTF-8 (a folder name) is replaced, never an exception.
  const std::string text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!(wrote && closed)) {
    if (error) *error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace plv::app
