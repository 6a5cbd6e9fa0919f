#include "live_config.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <sstream>

namespace plv::live {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// "name:line: a b c" built by appending (no chain of temporaries).
std::string at(const std::string& name, int line, std::initializer_list<std::string> parts) {
  std::string s = name;
  s += ':';
  s += std::to_string(line);
  s += ": ";
  for (const std::string& p : parts) s += p;
  return s;
}

struct Entry {
  std::string value;
  int line = 0;
};

class Reader {
 public:
  Reader(const std::map<std::string, Entry>& m, const std::string& name, std::string* error)
      : m_(m), name_(name), error_(error) {}
  bool ok() const { return ok_; }
  bool has(const std::string& k) const { return m_.count(k) != 0; }
  void str(const std::string& k, std::string* out) {
    if (has(k)) out->assign(m_.at(k).value);
  }
  template <typename T>
  void num(const std::string& k, T* out, double lo, double hi) {
    if (!has(k) || !ok_) return;
    const Entry& e = m_.at(k);
    errno = 0;
    char* end = nullptr;
    const double v = e.value.rfind("0x", 0) == 0 ? static_cast<double>(std::strtoul(e.value.c_str(), &end, 16))
                                                 : std::strtod(e.value.c_str(), &end);
    if (end == e.value.c_str() || *end != '\0' || errno != 0 || !std::isfinite(v) || v < lo || v > hi) {
      fail(e.line, k + ": expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got '" + e.value + "'");
      return;
    }
    *out = static_cast<T>(v);
  }
  void boolean(const std::string& k, bool* out) {
    if (!has(k) || !ok_) return;
    const Entry& e = m_.at(k);
    if (e.value == "true") {
      *out = true;
    } else if (e.value == "false") {
      *out = false;
    } else {
      fail(e.line, k + ": expected true or false, got '" + e.value + "'");
    }
  }
  void fail(int line, const std::string& msg) {
    if (ok_) *error_ = at(name_, line, {msg});
    ok_ = false;
  }

 private:
  static std::string fmt(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }
  const std::map<std::string, Entry>& m_;
  const std::string& name_;
  std::string* error_;
  bool ok_ = true;
};

const char* const kKnown[] = {
    "camera.device",     "camera.width",   "camera.height",      "camera.fps",  "camera.format",   "camera.exposure_us",
    "camera.readout_us", "camera.buffers", "camera.calibration", "imu.type",    "imu.interface",   "imu.fd",
    "imu.base_id",       "imu.spi_device", "imu.spi_speed_hz",   "imu.rate_hz", "imu.calibration", "record.path",
    "run.duration_s",    "run.variant",    "run.rate_hz",        "run.out",
};

}  // namespace

bool parse_live_config(const std::string& text, const std::string& name, LiveConfig* out, std::string* error) {
  std::map<std::string, Entry> m;
  std::istringstream in(text);
  std::string raw;
  std::string section;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    std::string line = raw;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (trim(line).empty()) continue;
    const bool indented = line[0] == ' ' || line[0] == '\t';
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      *error = at(name, line_no, {"expected 'key: value'"});
      return false;
    }
    const std::string key = trim(line.substr(0, colon));
    std::string value = trim(line.substr(colon + 1));
    if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front()) {
      value = value.substr(1, value.size() - 2);
    }
    if (key.empty()) {
      *error = at(name, line_no, {"empty key"});
      return false;
    }
    if (!indented) {
      if (value.empty()) {
        section = key;
        continue;
      }
      *error = at(name, line_no, {"top-level '", key, "' must be a section (camera, imu, record, run)"});
      return false;
    }
    if (section.empty()) {
      *error = at(name, line_no, {"indented key outside a section"});
      return false;
    }
    std::string full = section;
    full += '.';
    full += key;
    bool known = false;
    for (const char* k : kKnown) known = known || full == k;
    if (!known) {
      *error = at(name, line_no, {"unknown key '", full, "'"});
      return false;
    }
    if (m.count(full) != 0) {
      *error = at(name, line_no, {"'", full, "' given twice"});
      return false;
    }
    m[full] = Entry{value, line_no};
  }

  LiveConfig c;
  Reader r(m, name, error);
  r.str("camera.device", &c.camera.device);
  r.num("camera.width", &c.camera.width, 1, 16384);
  r.num("camera.height", &c.camera.height, 1, 16384);
  r.num("camera.fps", &c.camera.fps, 0, 1000);
  r.num("camera.buffers", &c.camera.buffers, 4, 16);
  double exposure_us = 0;
  double readout_us = 0;
  r.num("camera.exposure_us", &exposure_us, 0, 1e6);
  r.num("camera.readout_us", &readout_us, 0, 1e6);
  c.camera.exposure_ns = static_cast<TimeNs>(exposure_us * 1e3);
  c.camera.readout_ns = static_cast<TimeNs>(readout_us * 1e3);
  if (r.has("camera.format")) {
    std::string f;
    r.str("camera.format", &f);
    using drivers::v4l2::PixelFormat;
    if (f == "GREY") {
      c.camera.formats[0] = PixelFormat::kGrey;
      c.camera.n_formats = 1;
    } else if (f == "Y10") {
      c.camera.formats[0] = PixelFormat::kY10;
      c.camera.n_formats = 1;
    } else if (f == "YUYV") {
      c.camera.formats[0] = PixelFormat::kYuyv;
      c.camera.n_formats = 1;
    } else if (f != "auto") {
      r.fail(m.at("camera.format").line, "camera.format: expected GREY, Y10, YUYV or auto, got '" + f + "'");
    }
  }
  r.str("camera.calibration", &c.camera_calibration);
  std::string type = "can";
  r.str("imu.type", &type);
  if (type == "can") {
    c.imu = ImuKind::kCan;
  } else if (type == "adis16448") {
    c.imu = ImuKind::kAdis16448;
  } else {
    r.fail(m.at("imu.type").line, "imu.type: expected can or adis16448, got '" + type + "'");
  }
  r.str("imu.interface", &c.can.interface);
  r.boolean("imu.fd", &c.can.fd);
  r.num("imu.base_id", &c.can.base_id, 0, 0x7F7);
  r.str("imu.spi_device", &c.spi.path);
  r.num("imu.spi_speed_hz", &c.spi.speed_hz, 1000, 2e6);
  double rate = 200;
  r.num("imu.rate_hz", &rate, 1, 819.2);
  c.adis.poll_period_ns = static_cast<TimeNs>(std::llround(1e9 / rate));
  r.str("imu.calibration", &c.imu_calibration);
  r.str("record.path", &c.record_path);
  r.num("run.duration_s", &c.duration_s, 0.1, 86400);
  r.str("run.variant", &c.variant);
  r.num("run.rate_hz", &c.rate_hz, 1, 2000);
  r.str("run.out", &c.out_dir);
  if (!r.ok()) return false;
  *out = c;
  return true;
}

bool load_live_config(const std::string& path, LiveConfig* out, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_live_config(ss.str(), path, out, error);
}

}  // namespace plv::live
