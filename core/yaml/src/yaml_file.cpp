#include "plv/yaml/yaml_file.hpp"

#include <yaml-cpp/eventhandler.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <sstream>
#include <vector>

namespace plv::yaml {
namespace {

std::string where(std::string_view name, int line) {
  std::string s(name);
  s += ':';
  s += std::to_string(line);
  s += ": ";
  return s;
}

// Leading whitespace of 1-based `line` holds a tab.
bool tab_indented(std::string_view text, int line) {
  std::size_t pos = 0;
  for (int l = 1; l < line; ++l) {
    pos = text.find('\n', pos);
    if (pos == std::string_view::npos) return false;
    ++pos;
  }
  for (; pos < text.size() && (text[pos] == ' ' || text[pos] == '\t'); ++pos) {
    if (text[pos] == '\t') return true;
  }
  return false;
}

// Records where the second document starts (1-based line).
class DocumentStarts final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++count_ == 2) second_line = mark.line + 1;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  int second_line = 0;

 private:
  int count_ = 0;
};

// yaml-cpp's terse syntax messages, with what a user most likely did (yaml-cpp's words kept).
std::string explain(const std::string& msg) {
  if (msg == "end of sequence flow not found") return "a '[' list is not closed with ']' (" + msg + ")";
  if (msg == "end of map flow not found") return "a '{' mapping is not closed with '}' (" + msg + ")";
  if (msg == "illegal map value") {
    return "malformed 'key: value' here or on the line before: a missing ':' or a wrong indentation? (" + msg + ")";
  }
  return msg;
}

}  // namespace

bool read_text_file(const std::string& path, std::string* text, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    *error =
        path + (e == EISDIR ? ": is a directory, not a YAML file" : ": cannot open: " + std::string(std::strerror(e)));
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    *error = path + ": is a directory, not a YAML file";
    return false;
  }
  std::string out;
  std::vector<char> buf(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      *error = path +
               (e == EISDIR ? ": is a directory, not a YAML file" : ": cannot read: " + std::string(std::strerror(e)));
      return false;
    }
    if (n == 0) break;
    out.append(buf.data(), static_cast<std::size_t>(n));
    if (out.size() > kMaxTextBytes) {
      ::close(fd);
      *error = path + ": larger than 1 MiB, not a YAML file of this kind";
      return false;
    }
  }
  ::close(fd);
  *text = std::move(out);
  return true;
}

bool parse_document(std::string_view text, std::string_view name, YAML::Node* root, std::string* error) {
  if (text.size() > kMaxTextBytes) {
    *error = std::string(name) + ": larger than 1 MiB, not a YAML file of this kind";
    return false;
  }
  int line = 1;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      ++line;
    } else if ((u < 0x20 && c != '\t' && c != '\r') || u == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", u);
      *error = where(name, line) + "control character " + hex + " in the text (not a text YAML file?)";
      return false;
    }
  }
  try {
    // Not YAML::LoadAll: yaml-cpp 0.7 loops forever, allocating, on a stray ',' at document level
    // (LoadAll(",") never returns: each call yields an empty document without consuming the token).
    // So the documents are counted with a bounded number of parser calls, then the first is loaded.
    const std::string owned(text);
    std::istringstream in(owned);
    YAML::Parser parser(in);
    DocumentStarts starts;
    if (!parser.HandleNextDocument(starts)) {
      *root = YAML::Node();  // no document: empty text or comments only
      return true;
    }
    if (parser.HandleNextDocument(starts)) {
      *error = where(name, starts.second_line) +
               "more YAML after the document (a second '---' document or a stray ','?); the file must hold one";
      return false;
    }
    *root = YAML::Load(owned);
    return true;
  } catch (const YAML::Exception& e) {
    const int l = e.mark.line >= 0 ? e.mark.line + 1 : 0;
    std::string msg = where(name, l);
    if (l > 0 && tab_indented(text, l)) {
      msg += "tab in indentation (YAML indents with spaces); yaml-cpp: ";
    }
    msg += explain(e.msg);
    if (e.mark.column >= 0) msg += " (column " + std::to_string(e.mark.column + 1) + ")";
    *error = msg;
    return false;
  } catch (const std::exception& e) {
    *error = std::string(name) + ": YAML reader failed: " + e.what();
    return false;
  }
}

int line_of(const YAML::Node& node) {
  try {
    if (!node.IsDefined()) return 0;
    const int l = node.Mark().line;
    return l >= 0 ? l + 1 : 0;
  } catch (const YAML::Exception&) {
    return 0;
  }
}

int line_of_value(const YAML::Node& map, const std::string& key) {
  try {
    if (!map.IsMap()) return 0;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key) {
        return it->second.IsNull() ? line_of(it->first) : line_of(it->second);
      }
    }
    return 0;
  } catch (const YAML::Exception&) {
    return 0;
  }
}

std::string describe(const YAML::Node& node) {
  try {
    switch (node.Type()) {
      case YAML::NodeType::Undefined: return "nothing";
      case YAML::NodeType::Null: return "an empty value";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a mapping";
      case YAML::NodeType::Scalar: break;
    }
    std::string s = node.Scalar();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return "'" + s + "'";
  } catch (const YAML::Exception&) {
    return "nothing";
  }
}

bool check_mapping(const YAML::Node& map, std::string_view path, std::string_view name, std::string* error) {
  const std::string prefix = path.empty() ? std::string() : std::string(path) + ".";
  const std::string what = path.empty() ? std::string("the file") : "'" + std::string(path) + "'";
  try {
    if (!map.IsMap()) {
      *error = where(name, line_of(map)) + what + " must be a mapping of 'key: value', found " + describe(map);
      return false;
    }
    std::vector<std::pair<std::string, int>> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar() || key.Scalar().empty()) {
        *error = where(name, line_of(key)) + "a key of " + what + " is not a plain name (found " + describe(key) + ")";
        return false;
      }
      for (const auto& [k, l] : seen) {
        if (k == key.Scalar()) {
          std::string msg = where(name, line_of(key));
          msg += "duplicate key '";
          msg += prefix;
          msg += k;
          msg += "' (first on line ";
          msg += std::to_string(l);
          msg += ")";
          *error = msg;
          return false;
        }
      }
      seen.emplace_back(key.Scalar(), line_of(key));
    }
    return true;
  } catch (const YAML::Exception& e) {
    *error = where(name, line_of(map)) + e.msg;
    return false;
  }
}

bool to_finite_double(const std::string& text, double* value) {
  const char* b = text.data();
  const char* end = text.data() + text.size();
  if (b != end && *b == '+') ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, end, v);
  if (b == end || r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool to_int(const std::string& text, int* value) {
  int v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) return false;
  *value = v;
  return true;
}

bool finite_numbers(const YAML::Node& v, int key_line, const std::string& path, std::size_t n, double* out, int* line,
                    std::string* reason) {
  if (!v.IsDefined()) {
    *line = 0;
    *reason = "missing key '" + path + "'";
    return false;
  }
  if (!v.IsSequence()) {
    *line = key_line;
    *reason = "'" + path + "' must be a [list] of " + std::to_string(n) + " numbers, found " + describe(v);
    return false;
  }
  if (v.size() != n) {
    *line = line_of(v);
    *reason = "'" + path + "' must have " + std::to_string(n) + " values, has " + std::to_string(v.size());
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const YAML::Node item = v[i];
    if (!item.IsScalar() || !to_finite_double(item.Scalar(), &out[i])) {
      *line = line_of(item);
      *reason = "'" + path + "' value " + std::to_string(i + 1) + " (" + describe(item) + ") is not a finite number";
      return false;
    }
  }
  return true;
}

}  // namespace plv::yaml
