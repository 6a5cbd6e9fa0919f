#include "plv/cli/cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>

namespace plv::cli {
namespace {

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

// %g, but exact for the integers and short decimals used as bounds.
std::string show(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

enum class Read { kOk, kOutOfRange, kMalformed };

// The whole of s as one number (from_chars: no '+', no blanks, no suffix; '-' only for signed types).
Read classify(std::string_view s, const std::from_chars_result& r) {
  if (s.empty() || r.ptr != s.data() + s.size()) return Read::kMalformed;
  if (r.ec == std::errc::result_out_of_range) return Read::kOutOfRange;
  return r.ec == std::errc() ? Read::kOk : Read::kMalformed;
}

template <typename T>
Read read_whole(std::string_view s, T* v, int base = 10) {
  return classify(s, std::from_chars(s.data(), s.data() + s.size(), *v, base));
}

Read read_whole(std::string_view s, double* v) {
  return classify(s, std::from_chars(s.data(), s.data() + s.size(), *v, std::chars_format::general));
}

// Greedy word wrap to `width` columns; existing newlines are kept.
std::string wrap(const std::string& text, std::size_t width) {
  std::string out, word;
  std::size_t col = 0;
  const auto flush = [&] {
    if (word.empty()) return;
    if (col > 0 && col + 1 + word.size() > width) {
      out += '\n';
      col = 0;
    } else if (col > 0) {
      out += ' ';
      ++col;
    }
    out += word;
    col += word.size();
    word.clear();
  };
  for (const char c : text) {
    if (c == ' ' || c == '\n') {
      flush();
      if (c == '\n') {
        out += '\n';
        col = 0;
      }
    } else {
      word += c;
    }
  }
  flush();
  return out;
}

// CLI11 2.1 prints each description on one line however long; this wraps them to kLineWidth
// (CLI11 indents the continuation lines of an option's description itself).
class WrappingFormatter : public CLI::Formatter {
 public:
  static constexpr std::size_t kLineWidth = 110;
  static constexpr std::size_t kColumn = 36;
  WrappingFormatter() { column_width(kColumn); }
  std::string make_option_desc(const CLI::Option* opt) const override {
    return wrap(CLI::Formatter::make_option_desc(opt), kLineWidth - kColumn);
  }
  std::string make_description(const CLI::App* app) const override {
    const std::string d = CLI::Formatter::make_description(app);
    return d.empty() ? d : wrap(d, kLineWidth) + "\n";
  }
};

// "010", "-07": C's strtol(base 0), which CLI11 uses, reads these as octal. Refused rather than guessed.
bool leading_zero(std::string_view s) {
  if (!s.empty() && s[0] == '-') s.remove_prefix(1);
  return s.size() > 1 && s[0] == '0';
}

}  // namespace

void setup(CLI::App& app) {
  app.option_defaults()->always_capture_default();
  app.allow_extras(false);
  app.formatter(std::make_shared<WrappingFormatter>());
}

CLI::Validator integer(std::int64_t lo, std::int64_t hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        std::int64_t v = 0;
        const Read r = read_whole(s, &v);
        if (r == Read::kMalformed) return in_quotes(s) + " is not an integer";
        if (leading_zero(s)) return in_quotes(s) + " has a leading zero (octal?): write it without";
        if (r == Read::kOutOfRange || v < lo || v > hi) return in_quotes(s) + " is outside " + range;
        s = std::to_string(v);  // canonical decimal for CLI11's strtoll(base 0)
        return {};
      },
      range);
}

CLI::Validator unsigned_integer(std::uint64_t lo, std::uint64_t hi, bool hex) {
  const auto show_u = [hex](std::uint64_t v) {
    if (v == std::numeric_limits<std::uint64_t>::max()) return std::string("2^64-1");
    if (!hex) return std::to_string(v);
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(v));
    return std::string(buf);
  };
  const std::string range = show_u(lo) + ".." + show_u(hi);
  return CLI::Validator(
      [lo, hi, hex, range](std::string& s) -> std::string {
        std::uint64_t v = 0;
        const bool is_hex = hex && s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
        const std::string_view digits = is_hex ? std::string_view(s).substr(2) : std::string_view(s);
        const Read r = read_whole(digits, &v, is_hex ? 16 : 10);
        if (r == Read::kMalformed)
          return in_quotes(s) + (hex ? " is not a non-negative integer (decimal or 0x hexadecimal)"
                                     : " is not a non-negative integer");
        if (!is_hex && leading_zero(s)) return in_quotes(s) + " has a leading zero (octal?): write it without";
        if (r == Read::kOutOfRange || v < lo || v > hi) return in_quotes(s) + " is outside " + range;
        s = std::to_string(v);  // canonical decimal for CLI11's strtoull(base 0)
        return {};
      },
      range);
}

CLI::Validator real(double lo, double hi, End lo_end, End hi_end) {
  std::string range;
  if (std::isinf(hi)) {
    range = (lo_end == End::kOpen ? "> " : ">= ") + show(lo);
  } else {
    range = (lo_end == End::kOpen ? "(" : "[") + show(lo) + ", " + show(hi) + (hi_end == End::kOpen ? ")" : "]");
  }
  return CLI::Validator(
      [lo, hi, lo_end, hi_end, range](std::string& s) -> std::string {
        double v = 0.0;
        // from_chars (general format) takes no '+', no blanks, no hex; "nan" and "inf" parse but are
        // not finite.
        if (read_whole(s, &v) != Read::kOk || !std::isfinite(v)) return in_quotes(s) + " is not a finite number";
        const bool below = lo_end == End::kOpen ? !(v > lo) : !(v >= lo);
        const bool above = hi_end == End::kOpen ? !(v < hi) : !(v <= hi);
        if (below || above) return in_quotes(s) + (std::isinf(hi) ? " is not " : " is outside ") + range;
        // Exact hexadecimal spelling: CLI11 reads it with strtold and narrows to double, which would
        // otherwise round twice (decimal -> long double -> double).
        char buf[64];
        std::snprintf(buf, sizeof buf, "%a", v);
        s = buf;
        return {};
      },
      range);
}

CLI::Validator positive(double hi) { return real(0.0, hi, End::kOpen, End::kClosed); }

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& e) {
    // CLI11 checks required options and values before it complains about arguments it did not
    // recognise, so "--outt d" would only say "--out is required": name the unrecognised ones first.
    const std::vector<std::string> extra = app.remaining();
    if (!extra.empty() && dynamic_cast<const CLI::ExtrasError*>(&e) == nullptr) {
      err << app.get_name() << ": "
          << (extra.size() == 1 ? "The following argument was not expected:"
                                : "The following arguments were not expected:");
      for (const std::string& x : extra) err << " " << x;
      err << "\n";
    }
    err << app.get_name() << ": " << e.what() << "\n"
        << "Run '" << app.get_name() << " --help' for the options.\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace plv::cli
