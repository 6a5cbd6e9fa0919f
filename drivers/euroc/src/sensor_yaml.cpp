#include "plv/drivers/euroc/sensor_yaml.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace plv::drivers::euroc {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool parse_number(std::string_view s, double* v) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*v);
}

struct Value {
  int line = 0;
  std::string text;  ///< scalar, or the inside of a flow list (brackets removed)
  bool is_list = false;
};

/// Flat "key" / "parent.key" -> value; false with "<name>:<line>: reason" on malformed input.
bool tokenize(std::string_view text, std::string_view name, std::map<std::string, Value>* out, std::string* error) {
  auto fail = [&](int line, const std::string& why) {
    if (error) *error = std::string(name) + ":" + std::to_string(line) + ": " + why;
    return false;
  };
  std::string parent;
  Value* open_list = nullptr;  // a flow list that continues on the next lines
  int lineno = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view raw = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++lineno;
    for (char c : raw) {
      if (c == '\0' || (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r')) {
        return fail(lineno, "control character in input");
      }
    }
    if (const std::size_t hash = raw.find('#'); hash != std::string_view::npos) raw = raw.substr(0, hash);
    const std::string_view body = trim(raw);
    if (body.empty()) continue;
    if (open_list) {
      const std::size_t close = body.find(']');
      open_list->text += " ";
      open_list->text += std::string(body.substr(0, close));
      if (close != std::string_view::npos) {
        if (!trim(body.substr(close + 1)).empty()) return fail(lineno, "text after ']'");
        open_list = nullptr;
      }
      continue;
    }
    if (body.front() == '%' || body == "---" || body == "...") continue;
    const bool indented = raw.front() == ' ' || raw.front() == '\t';
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos) return fail(lineno, "expected 'key: value'");
    const std::string key(trim(body.substr(0, colon)));
    const std::string_view value = trim(body.substr(colon + 1));
    if (key.empty() || key.find_first_of(" []{},") != std::string::npos) return fail(lineno, "invalid key");
    if (indented && parent.empty()) return fail(lineno, "indented key '" + key + "' outside a block");
    if (!indented) parent.clear();
    std::string full = indented ? parent : key;
    if (indented) full.append(".").append(key);
    if (value.empty()) {
      if (indented) return fail(lineno, "nested block '" + key + "' (only one level is supported)");
      parent = key;
      continue;
    }
    if (out->count(full)) return fail(lineno, "duplicate key '" + full + "'");
    Value& v = (*out)[full];
    v.line = lineno;
    if (value.front() == '[') {
      v.is_list = true;
      const std::size_t close = value.find(']');
      v.text = std::string(value.substr(1, close == std::string_view::npos ? std::string_view::npos : close - 1));
      if (close == std::string_view::npos) {
        open_list = &v;
      } else if (!trim(value.substr(close + 1)).empty()) {
        return fail(lineno, "text after ']'");
      }
    } else {
      v.text = std::string(value);
    }
  }
  if (open_list) return fail(open_list->line, "flow list not closed with ']'");
  return true;
}

bool read_text(const std::string& path, std::string* text, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (error) *error = path + ": cannot open";
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  *text = ss.str();
  return true;
}

}  // namespace

bool parse_imu_yaml(std::string_view text, std::string_view name, ImuCalibration* out, std::string* error) {
  std::map<std::string, Value> kv;
  if (!tokenize(text, name, &kv, error)) return false;
  auto fail = [&](int line, const std::string& why) {
    if (error) *error = std::string(name) + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + why;
    return false;
  };
  ImuCalibration c;
  const struct {
    const char* key;
    double* dst;
  } scalars[] = {{"gyroscope_noise_density", &c.gyro_noise_density},
                 {"gyroscope_random_walk", &c.gyro_random_walk},
                 {"accelerometer_noise_density", &c.accel_noise_density},
                 {"accelerometer_random_walk", &c.accel_random_walk},
                 {"rate_hz", &c.rate_hz}};
  for (const auto& s : scalars) {
    const auto it = kv.find(s.key);
    if (it == kv.end()) return fail(0, std::string("missing key '") + s.key + "'");
    if (it->second.is_list || !parse_number(it->second.text, s.dst) || !(*s.dst > 0.0)) {
      return fail(it->second.line, std::string("'") + s.key + "' must be a positive number");
    }
  }
  if (const auto it = kv.find("T_BS.data"); it != kv.end()) {
    std::vector<double> vals;
    std::string_view rest = it->second.text;
    while (!trim(rest).empty()) {
      const std::size_t comma = rest.find(',');
      double v = 0.0;
      if (!parse_number(rest.substr(0, comma), &v)) return fail(it->second.line, "T_BS.data: not a number");
      vals.push_back(v);
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
    if (vals.size() != 16) return fail(it->second.line, "T_BS.data: expected 16 numbers");
    for (int r = 0; r < 4; ++r) {
      for (int col = 0; col < 4; ++col)
        c.T_B_S(r, col) =
            vals[static_cast<std::size_t>(4) * static_cast<std::size_t>(r) + static_cast<std::size_t>(col)];
    }
    const Eigen::Matrix3d R = c.T_B_S.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 ||
        c.T_B_S.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
      return fail(it->second.line, "T_BS is not a rigid transform");
    }
  }
  *out = c;
  return true;
}

bool load_imu_yaml(const std::string& path, ImuCalibration* out, std::string* error) {
  std::string text;
  return read_text(path, &text, error) && parse_imu_yaml(text, path, out, error);
}

bool parse_body_yaml(std::string_view text, std::string_view name, BodyInfo* out, std::string* error) {
  std::map<std::string, Value> kv;
  if (!tokenize(text, name, &kv, error)) return false;
  BodyInfo b;
  if (const auto it = kv.find("comment"); it != kv.end()) b.comment = it->second.text;
  *out = b;
  return true;
}

bool load_body_yaml(const std::string& path, BodyInfo* out, std::string* error) {
  std::string text;
  return read_text(path, &text, error) && parse_body_yaml(text, path, out, error);
}

}  // namespace plv::drivers::euroc
