#include "live_config.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <initializer_list>
#include <sstream>
#include <vector>

#include "plv/yaml/yaml_file.hpp"

namespace plv::live {

namespace {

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
    "camera.device",      "camera.width",      "camera.height",   "camera.fps",         "camera.format",
    "camera.exposure_us", "camera.readout_us", "camera.buffers",  "camera.calibration", "camera.controls",
    "imu.type",           "imu.interface",     "imu.fd",          "imu.base_id",        "imu.spi_device",
    "imu.spi_speed_hz",   "imu.rate_hz",       "imu.calibration", "record.path",        "run.duration_s",
    "run.variant",        "run.rate_hz",       "run.out",
};

}  // namespace

bool parse_live_config(const std::string& text, const std::string& name, LiveConfig* out, std::string* error) {
  // yaml-cpp (plv/yaml/yaml_file.hpp) into the flat "section.key" -> (text, line) map the checks
  // below read; an empty file (or comments only) leaves every default.
  std::map<std::string, Entry> m;
  YAML::Node root;
  try {
    if (!plv::yaml::parse_document(text, name, &root, error)) return false;
    if (!root.IsNull() && !plv::yaml::check_mapping(root, "", name, error)) return false;
    for (auto sec = root.begin(); root.IsMap() && sec != root.end(); ++sec) {
      const std::string section = sec->first.Scalar();
      const YAML::Node body = sec->second;
      const int sec_line = plv::yaml::line_of(sec->first);
      if (!body.IsMap() && !body.IsNull()) {
        *error = at(name, sec_line, {"top-level '", section, "' must be a section (camera, imu, record, run)"});
        return false;
      }
      if (section != "camera" && section != "imu" && section != "record" && section != "run") {
        *error = at(name, sec_line, {"unknown section '", section, "' (camera, imu, record, run)"});
        return false;
      }
      if (body.IsNull()) continue;  // "record:" with everything commented out
      if (!plv::yaml::check_mapping(body, section, name, error)) return false;
      for (auto kv = body.begin(); kv != body.end(); ++kv) {
        std::string full = section;
        full += '.';
        full += kv->first.Scalar();
        const int key_line = plv::yaml::line_of(kv->first);
        bool known = false;
        for (const char* k : kKnown) known = known || full == k;
        if (!known) {
          *error = at(name, key_line, {"unknown key '", full, "'"});
          return false;
        }
        const YAML::Node v = kv->second;
        if (!v.IsScalar() && !v.IsNull()) {
          *error = at(name, key_line, {full, ": expected a single value, found ", plv::yaml::describe(v)});
          return false;
        }
        m[full] = Entry{v.IsScalar() ? v.Scalar() : std::string(), key_line};
      }
    }
  } catch (const std::exception& e) {  // yaml-cpp's accessors; not expected after the checks
    *error = name + ": YAML reader failed: " + e.what();
    return false;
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
  if (r.has("camera.controls") && r.ok()) {
    r.str("camera.controls", &c.camera.controls);
    std::vector<drivers::v4l2::ControlSetting> controls;
    std::string why;
    if (!drivers::v4l2::parse_controls(c.camera.controls, &controls, &why)) {
      r.fail(m.at("camera.controls").line, "camera.controls: " + why);
    }
  }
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
  std::string text;
  return plv::yaml::read_text_file(path, &text, error) && parse_live_config(text, path, out, error);
}

}  // namespace plv::live
