#include "plv/frontend/camera_yaml.hpp"

#include <Eigen/Dense>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace plv::frontend {
namespace {

struct Entry {
  std::string key;  ///< "a" or "parent.a"
  int line = 0;     ///< where the key appears (1-based)
  bool is_list = false;
  std::string scalar;
  std::vector<std::string> items;
};

struct Failure {
  int line;
  std::string reason;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool valid_key(std::string_view k) {
  if (k.empty()) return false;
  for (char c : k) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// Split the inside of a flow list "a, b, c" into trimmed items; empty items are an error.
bool split_items(std::string_view inner, std::vector<std::string>* items) {
  items->clear();
  if (trim(inner).empty()) return true;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = inner.find(',', start);
    const std::string_view item =
        trim(inner.substr(start, comma == std::string_view::npos ? inner.npos : comma - start));
    if (item.empty() || item.find_first_of("[]{}:") != std::string_view::npos) return false;
    items->emplace_back(item);
    if (comma == std::string_view::npos) return true;
    start = comma + 1;
  }
}

// Parse the whole text into flat entries; returns false with *fail set.
bool tokenize(std::string_view text, std::vector<Entry>* entries, Failure* fail) {
  std::vector<std::string_view> lines;
  for (std::size_t pos = 0; pos <= text.size();) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) {
      lines.push_back(text.substr(pos));
      break;
    }
    lines.push_back(text.substr(pos, nl - pos));
    pos = nl + 1;
  }
  std::string parent;  // current block key (indented entries belong to it)
  int parent_indent = -1;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int lineno = static_cast<int>(i) + 1;
    std::string_view raw = lines[i];
    for (char c : raw) {
      if (c == '\0' || (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r')) {
        *fail = {lineno, "control character in input"};
        return false;
      }
    }
    if (const std::size_t hash = raw.find('#'); hash != std::string_view::npos) raw = raw.substr(0, hash);
    if (trim(raw).empty()) continue;
    int indent = 0;
    while (static_cast<std::size_t>(indent) < raw.size() && (raw[indent] == ' ' || raw[indent] == '\t')) {
      if (raw[indent] == '\t') {
        *fail = {lineno, "tab in indentation"};
        return false;
      }
      ++indent;
    }
    const std::string_view body = trim(raw);
    if (body == "---" || body == "...") continue;  // document markers
    if (indent == 0 && body.front() == '%') {      // directive, e.g. "%YAML:1.0" (OpenCV style)
      if (!entries->empty()) {
        *fail = {lineno, "directive after content"};
        return false;
      }
      continue;
    }
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos) {
      *fail = {lineno, "expected 'key: value'"};
      return false;
    }
    const std::string_view key = trim(body.substr(0, colon));
    std::string_view value = trim(body.substr(colon + 1));
    if (!valid_key(key)) {
      *fail = {lineno, "invalid key '" + std::string(key) + "'"};
      return false;
    }
    Entry e;
    e.line = lineno;
    if (indent == 0) {
      parent.clear();
      parent_indent = -1;
      e.key = std::string(key);
    } else {
      if (parent.empty()) {
        *fail = {lineno, "indented key '" + std::string(key) + "' outside a block"};
        return false;
      }
      if (parent_indent < 0) parent_indent = indent;
      if (indent != parent_indent) {
        *fail = {lineno, "inconsistent indentation"};
        return false;
      }
      e.key = parent + "." + std::string(key);
    }
    if (value.empty()) {
      if (indent != 0) {
        *fail = {lineno, "nested blocks deeper than one level are not supported"};
        return false;
      }
      parent = e.key;  // a block: its entries follow, indented
      continue;
    }
    if (value.front() == '[') {
      // A flow list; it may continue on the following lines until its ']'.
      std::string acc(value.substr(1));
      std::size_t j = i;
      while (acc.find(']') == std::string::npos) {
        if (++j >= lines.size()) {
          *fail = {lineno, "unterminated '[' list for '" + e.key + "'"};
          return false;
        }
        std::string_view more = lines[j];
        if (const std::size_t hash = more.find('#'); hash != std::string_view::npos) more = more.substr(0, hash);
        for (char c : more) {
          if (c == '\0' || (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r')) {
            *fail = {static_cast<int>(j) + 1, "control character in input"};
            return false;
          }
        }
        acc += ' ';
        acc += std::string(trim(more));
      }
      const std::size_t close = acc.find(']');
      if (acc.find('[') != std::string::npos) {
        *fail = {lineno, "nested lists are not supported ('" + e.key + "')"};
        return false;
      }
      if (!trim(std::string_view(acc).substr(close + 1)).empty()) {
        *fail = {static_cast<int>(j) + 1, "text after ']' in '" + e.key + "'"};
        return false;
      }
      if (!split_items(std::string_view(acc).substr(0, close), &e.items)) {
        *fail = {lineno, "malformed list for '" + e.key + "'"};
        return false;
      }
      e.is_list = true;
      i = j;
    } else {
      e.scalar = std::string(value);
    }
    for (const Entry& other : *entries) {
      if (other.key == e.key) {
        *fail = {lineno, "duplicate key '" + e.key + "' (first on line " + std::to_string(other.line) + ")"};
        return false;
      }
    }
    entries->push_back(std::move(e));
  }
  return true;
}

bool to_double(const std::string& s, double* v) {
  const char* b = s.data();
  const char* end = s.data() + s.size();
  if (b != end && *b == '+') ++b;
  const auto r = std::from_chars(b, end, *v);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(*v);
}

bool to_int(const std::string& s, int* v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

class Reader {
 public:
  explicit Reader(const std::vector<Entry>& e) : entries_(e) {}

  const Entry* find(const std::string& key) const {
    for (const Entry& e : entries_)
      if (e.key == key) return &e;
    return nullptr;
  }

  // A list of exactly n finite numbers.
  bool numbers(const std::string& key, std::size_t n, double* out, Failure* fail) const {
    const Entry* e = find(key);
    if (!e) {
      *fail = {0, "missing key '" + key + "'"};
      return false;
    }
    if (!e->is_list) {
      *fail = {e->line, "'" + key + "' must be a [list]"};
      return false;
    }
    if (e->items.size() != n) {
      *fail = {e->line,
               "'" + key + "' must have " + std::to_string(n) + " values, has " + std::to_string(e->items.size())};
      return false;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!to_double(e->items[i], &out[i])) {
        *fail = {e->line,
                 "'" + key + "' value " + std::to_string(i + 1) + " ('" + e->items[i] + "') is not a finite number"};
        return false;
      }
    }
    return true;
  }

  bool scalar(const std::string& key, std::string* out, Failure* fail) const {
    const Entry* e = find(key);
    if (!e) {
      *fail = {0, "missing key '" + key + "'"};
      return false;
    }
    if (e->is_list) {
      *fail = {e->line, "'" + key + "' must be a scalar"};
      return false;
    }
    *out = e->scalar;
    return true;
  }

  int line_of(const std::string& key) const {
    const Entry* e = find(key);
    return e ? e->line : 0;
  }

 private:
  const std::vector<Entry>& entries_;
};

bool build(const std::vector<Entry>& entries, CameraModel* cam, Failure* fail) {
  const Reader rd(entries);
  // resolution
  {
    const Entry* e = rd.find("resolution");
    if (!e) {
      *fail = {0, "missing key 'resolution'"};
      return false;
    }
    if (!e->is_list || e->items.size() != 2) {
      *fail = {e->line, "'resolution' must be [width, height]"};
      return false;
    }
    if (!to_int(e->items[0], &cam->width) || !to_int(e->items[1], &cam->height) || cam->width <= 0 ||
        cam->height <= 0 || cam->width > 65536 || cam->height > 65536) {
      *fail = {e->line, "'resolution' must be two positive integers (at most 65536)"};
      return false;
    }
  }
  // camera_model (optional; only pinhole)
  if (rd.find("camera_model")) {
    std::string model;
    if (!rd.scalar("camera_model", &model, fail)) return false;
    if (model != "pinhole") {
      *fail = {rd.line_of("camera_model"), "camera_model '" + model + "' is not supported (only pinhole)"};
      return false;
    }
  }
  double k[4];
  if (!rd.numbers("intrinsics", 4, k, fail)) return false;
  if (!(k[0] > 0.0 && k[1] > 0.0)) {
    *fail = {rd.line_of("intrinsics"), "focal lengths fu, fv must be positive"};
    return false;
  }
  cam->fx = k[0];
  cam->fy = k[1];
  cam->cx = k[2];
  cam->cy = k[3];
  std::string dm;
  if (!rd.scalar("distortion_model", &dm, fail)) return false;
  if (dm == "radial-tangential" || dm == "radtan") {
    cam->distortion = Distortion::kRadialTangential;
  } else if (dm == "equidistant") {
    cam->distortion = Distortion::kEquidistant;
  } else {
    *fail = {rd.line_of("distortion_model"),
             "distortion_model '" + dm + "' is not supported (radial-tangential or equidistant)"};
    return false;
  }
  double d[4];
  if (!rd.numbers("distortion_coefficients", 4, d, fail)) return false;
  for (int i = 0; i < 4; ++i) cam->coeffs[i] = d[i];
  // T_BS
  {
    if (!rd.find("T_BS.data")) {
      *fail = {rd.line_of("T_BS"), "missing key 'T_BS' with 'data'"};
      return false;
    }
    for (const char* rc : {"T_BS.rows", "T_BS.cols"}) {
      if (rd.find(rc)) {
        std::string s;
        int v = 0;
        if (!rd.scalar(rc, &s, fail)) return false;
        if (!to_int(s, &v) || v != 4) {
          *fail = {rd.line_of(rc), std::string("'") + rc + "' must be 4"};
          return false;
        }
      }
    }
    double t[16];
    if (!rd.numbers("T_BS.data", 16, t, fail)) return false;
    const int line = rd.line_of("T_BS.data");
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = t[4 * r + c];
    if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
      *fail = {line, "'T_BS' last row must be [0, 0, 0, 1]"};
      return false;
    }
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || R.determinant() <= 0.0) {
      *fail = {line, "'T_BS' rotation is not a rotation (orthonormal within 1e-4, det +1)"};
      return false;
    }
    // Project onto SO(3) so that downstream code sees an exact rotation.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    cam->R_I_C = svd.matrixU() * svd.matrixV().transpose();
    cam->p_C_in_I = T.topRightCorner<3, 1>();
  }
  return true;
}

}  // namespace

bool parse_camera_yaml(std::string_view text, std::string_view name, CameraModel* out, std::string* error) {
  std::vector<Entry> entries;
  Failure fail{0, ""};
  CameraModel cam;
  if (!tokenize(text, &entries, &fail) || !build(entries, &cam, &fail)) {
    if (error) {
      *error = std::string(name) + ":" + (fail.line > 0 ? std::to_string(fail.line) : std::string("EOF")) + ": " +
               fail.reason;
    }
    return false;
  }
  *out = cam;
  return true;
}

bool load_camera_yaml(const std::string& path, CameraModel* out, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (error) *error = path + ":0: cannot open file";
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_camera_yaml(ss.str(), path, out, error);
}

}  // namespace plv::frontend
