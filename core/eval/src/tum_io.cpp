#include "plv/eval/tum_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace plv::eval {

namespace {

bool fail(std::string* error, const std::string& name, int line, const std::string& why) {
  if (error != nullptr) *error = name + ":" + std::to_string(line) + ": " + why;
  return false;
}

/// Strict double: the whole token, finite.
bool parse_double(const std::string& tok, double& v) {
  if (tok.empty()) return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtod(tok.c_str(), &end);
  return errno == 0 && end == tok.c_str() + tok.size() && std::isfinite(v);
}

/// Seconds with up to nanosecond digits to int64 ns without going through a double (a double has
/// only ~16 significant digits: 1403638538.577829376 s would lose its last digits).
bool parse_seconds_ns(const std::string& tok, TimeNs& t) {
  std::size_t i = 0;
  bool neg = false;
  if (i < tok.size() && (tok[i] == '-' || tok[i] == '+')) neg = tok[i++] == '-';
  std::int64_t sec = 0, frac = 0;
  int sec_digits = 0, frac_digits = 0;
  constexpr std::int64_t kMaxSeconds = 9'223'372'035;  // t * 1e9 + 999999999 still fits an int64
  for (; i < tok.size() && tok[i] >= '0' && tok[i] <= '9'; ++i, ++sec_digits) {
    if (sec_digits >= 10) return false;  // also keeps sec * 10 from overflowing
    sec = sec * 10 + (tok[i] - '0');
  }
  if (sec > kMaxSeconds) return false;
  if (i < tok.size() && tok[i] == '.') {
    for (++i; i < tok.size() && tok[i] >= '0' && tok[i] <= '9'; ++i) {
      if (frac_digits < 9) {
        frac = frac * 10 + (tok[i] - '0');
        ++frac_digits;
      }
    }
  }
  if (i != tok.size() || sec_digits + frac_digits == 0) return false;
  for (int k = frac_digits; k < 9; ++k) frac *= 10;
  t = sec * kNsPerS + frac;
  if (neg) t = -t;
  return true;
}

}  // namespace

bool parse_tum(const std::string& text, const std::string& name, Trajectory& out, std::string* error) {
  out.clear();
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    std::string tok[8], extra;
    int k = 0;
    while (k < 8 && (ls >> tok[k])) ++k;
    if (k < 8) return fail(error, name, n, "expected 8 fields (t tx ty tz qx qy qz qw), found " + std::to_string(k));
    if (ls >> extra) return fail(error, name, n, "more than 8 fields");
    StampedPose p;
    if (!parse_seconds_ns(tok[0], p.t_ns)) return fail(error, name, n, "bad timestamp '" + tok[0] + "'");
    double v[7];
    for (int j = 0; j < 7; ++j) {
      if (!parse_double(tok[j + 1], v[j])) return fail(error, name, n, "bad number '" + tok[j + 1] + "'");
    }
    const Quat q(v[6], v[3], v[4], v[5]);  // w, x, y, z
    const double qn = q.norm();
    if (!(qn > 0.9 && qn < 1.1)) return fail(error, name, n, "quaternion norm " + std::to_string(qn) + " is not ~1");
    p.p_I_in_W = Vec3(v[0], v[1], v[2]);
    p.R_W_I = q.normalized().toRotationMatrix();
    if (!out.empty() && p.t_ns <= out.back().t_ns) return fail(error, name, n, "timestamp does not increase");
    out.push_back(p);
  }
  return true;
}

bool read_tum(const std::string& path, Trajectory& out, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (error != nullptr) *error = "cannot read " + path;
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_tum(ss.str(), path, out, error);
}

std::string format_tum_line(const StampedPose& p) {
  const Quat q(p.R_W_I);
  const TimeNs a = p.t_ns < 0 ? -p.t_ns : p.t_ns;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s%lld.%09lld %.9f %.9f %.9f %.9f %.9f %.9f %.9f", p.t_ns < 0 ? "-" : "",
                static_cast<long long>(a / kNsPerS), static_cast<long long>(a % kNsPerS), p.p_I_in_W.x(),
                p.p_I_in_W.y(), p.p_I_in_W.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

bool write_tum(const std::string& path, const Trajectory& t, std::string* error) {
  std::ofstream f(path);
  if (!f) {
    if (error != nullptr) *error = "cannot write " + path;
    return false;
  }
  f << "# timestamp tx ty tz qx qy qz qw\n";
  for (const StampedPose& p : t) f << format_tum_line(p) << '\n';
  if (!f) {
    if (error != nullptr) *error = "write failed: " + path;
    return false;
  }
  return true;
}

}  // namespace plv::eval
