// plv::cli: the strict number validators (against an independent reference, on random strings) and
// the parse-or-exit helper.
#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "plv/cli/cli.hpp"

namespace {

struct Outcome {
  std::optional<int> rc;  ///< plv::cli::parse's answer
  std::string out, err;
};

template <typename T>
Outcome run(T* value, const CLI::Validator& v, const std::vector<std::string>& args) {
  CLI::App app{"test program", "prog"};
  plv::cli::setup(app);
  app.add_option("--x", *value, "the value")->transform(v);
  std::vector<const char*> argv = {"prog"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  Outcome o;
  o.rc = plv::cli::parse(app, static_cast<int>(argv.size()), argv.data(), out, err);
  o.out = out.str();
  o.err = err.str();
  return o;
}

// Reference: the spelling the validators promise, checked with a regular expression, and the value
// read with strtoll / strtoull / strtod.
bool ref_integer(const std::string& s, long long lo, long long hi, long long* v) {
  if (!std::regex_match(s, std::regex("-?(0|[1-9][0-9]*)"))) return false;
  errno = 0;
  *v = std::strtoll(s.c_str(), nullptr, 10);
  return errno == 0 && *v >= lo && *v <= hi;
}
bool ref_unsigned(const std::string& s, unsigned long long hi, bool hex, unsigned long long* v) {
  const bool is_hex = hex && std::regex_match(s, std::regex("0[xX][0-9a-fA-F]+"));
  if (!is_hex && !std::regex_match(s, std::regex("0|[1-9][0-9]*"))) return false;
  errno = 0;
  *v = std::strtoull(s.c_str(), nullptr, is_hex ? 16 : 10);
  return errno == 0 && *v <= hi;
}
bool ref_real(const std::string& s, double lo, double hi, double* v) {
  if (!std::regex_match(s, std::regex("-?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?"))) return false;
  errno = 0;
  *v = std::strtod(s.c_str(), nullptr);
  return errno == 0 && std::isfinite(*v) && *v > lo && *v <= hi;  // the interval (lo, hi]
}

std::string random_token(std::mt19937_64& rng) {
  static const std::string alphabet = "0123456789-+.eExXaAfg \t";
  std::uniform_int_distribution<int> len(0, 8), pick(0, static_cast<int>(alphabet.size()) - 1), digit(0, 9);
  std::string s;
  const int n = len(rng);
  for (int i = 0; i < n; ++i) s += (rng() % 3 == 0) ? alphabet[pick(rng)] : static_cast<char>('0' + digit(rng));
  return s;
}

TEST(CliValidators, IntegerAgreesWithTheReferenceOnRandomStrings) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < 4000; ++i) {
    const std::string s = random_token(rng);
    int x = 7;
    const Outcome o = run(&x, plv::cli::integer(-50, 1000), {"--x", s});
    long long want = 0;
    const bool ok = ref_integer(s, -50, 1000, &want);
    ASSERT_EQ(!o.rc.has_value(), ok) << "'" << s << "': " << o.err;
    if (ok) {
      EXPECT_EQ(x, want) << s;
    } else {
      EXPECT_EQ(*o.rc, 2);
      EXPECT_NE(o.err.find("prog: --x: '" + s + "'"), std::string::npos) << o.err;
    }
  }
}

TEST(CliValidators, UnsignedAgreesWithTheReferenceOnRandomStrings) {
  std::mt19937_64 rng(13);
  for (const bool hex : {false, true}) {
    for (int i = 0; i < 3000; ++i) {
      std::string s = random_token(rng);
      if (hex && i % 2 == 0) s = "0x" + s;
      unsigned long long x = 7;
      const Outcome o = run(&x, plv::cli::unsigned_integer(0, 0x7F7, hex), {"--x", s});
      unsigned long long want = 0;
      const bool ok = ref_unsigned(s, 0x7F7, hex, &want);
      ASSERT_EQ(!o.rc.has_value(), ok) << "'" << s << "' hex " << hex << ": " << o.err;
      if (ok) {
        EXPECT_EQ(x, want) << s;
      }
    }
  }
}

TEST(CliValidators, RealAgreesWithTheReferenceOnRandomStrings) {
  std::mt19937_64 rng(14);
  for (int i = 0; i < 4000; ++i) {
    const std::string s = random_token(rng);
    double x = 7.0;
    const Outcome o = run(&x, plv::cli::positive(3600.0), {"--x", s});
    double want = 0.0;
    const bool ok = ref_real(s, 0.0, 3600.0, &want);
    ASSERT_EQ(!o.rc.has_value(), ok) << "'" << s << "': " << o.err;
    if (ok) {
      EXPECT_EQ(x, want) << s;  // exactly: no double rounding on the way to CLI11
    }
  }
}

TEST(CliValidators, TheCasesCli11AloneGetsWrong) {
  unsigned long long u = 5;
  // strtoull would wrap "-1" to 2^64 - 1 and clamp an overflow.
  EXPECT_EQ(run(&u, plv::cli::unsigned_integer(0, std::numeric_limits<std::uint64_t>::max()), {"--x", "-1"}).rc, 2);
  const Outcome big = run(&u, plv::cli::unsigned_integer(0, std::numeric_limits<std::uint64_t>::max()),
                          {"--x", "18446744073709551616"});
  EXPECT_EQ(big.rc, 2);
  EXPECT_NE(big.err.find("is outside 0..2^64-1"), std::string::npos) << big.err;
  EXPECT_FALSE(
      run(&u, plv::cli::unsigned_integer(0, std::numeric_limits<std::uint64_t>::max()), {"--x", "18446744073709551615"})
          .rc.has_value());
  EXPECT_EQ(u, std::numeric_limits<std::uint64_t>::max());
  int i = 0;
  const Outcome octal = run(&i, plv::cli::integer(0, 100), {"--x", "010"});  // strtol(base 0): 8
  EXPECT_EQ(octal.rc, 2);
  EXPECT_NE(octal.err.find("'010' has a leading zero"), std::string::npos) << octal.err;
  EXPECT_EQ(run(&i, plv::cli::integer(-100, 100), {"--x", "-07"}).rc, 2);
  EXPECT_EQ(run(&u, plv::cli::unsigned_integer(0, 100), {"--x", "00"}).rc, 2);
  ASSERT_FALSE(run(&u, plv::cli::unsigned_integer(0, 100, true), {"--x", "0x0010"}).rc.has_value());
  EXPECT_EQ(u, 16U);
  ASSERT_FALSE(run(&i, plv::cli::integer(-100, 100), {"--x", "-0"}).rc.has_value());
  EXPECT_EQ(i, 0);
  EXPECT_EQ(run(&i, plv::cli::integer(0, 100), {"--x", "0x10"}).rc, 2);
  EXPECT_EQ(run(&i, plv::cli::integer(0, 100), {"--x", "+5"}).rc, 2);
  EXPECT_EQ(run(&i, plv::cli::integer(0, 100), {"--x", " 5"}).rc, 2);
  EXPECT_EQ(run(&i, plv::cli::integer(0, 100), {"--x", "5 "}).rc, 2);
  EXPECT_EQ(run(&i, plv::cli::integer(0, 100), {"--x", "1e2"}).rc, 2);
  double d = 0.0;
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity", "0x1p3", "1e999", "", "1,5"}) {
    const Outcome o = run(&d, plv::cli::real(-10.0, 10.0), {"--x", bad});
    EXPECT_EQ(o.rc, 2) << bad;
    EXPECT_NE(o.err.find("is not a finite number"), std::string::npos) << bad << ": " << o.err;
  }
  // Interval ends.
  EXPECT_EQ(run(&d, plv::cli::positive(), {"--x", "0"}).rc, 2);
  EXPECT_NE(run(&d, plv::cli::positive(), {"--x", "-0"}).err.find("'-0' is not > 0"), std::string::npos);
  EXPECT_FALSE(run(&d, plv::cli::positive(), {"--x", "1e300"}).rc.has_value());
  EXPECT_FALSE(run(&d, plv::cli::real(0.0, 2.0), {"--x", "2"}).rc.has_value());
  EXPECT_EQ(run(&d, plv::cli::real(0.0, 2.0, plv::cli::End::kClosed, plv::cli::End::kOpen), {"--x", "2"}).rc, 2);
  EXPECT_FALSE(run(&d, plv::cli::real(0.0, 2.0), {"--x", "0"}).rc.has_value());
  EXPECT_EQ(run(&d, plv::cli::real(0.0, 2.0, plv::cli::End::kOpen), {"--x", "0"}).rc, 2);
  EXPECT_FALSE(run(&d, plv::cli::real(0.0, 2.0), {"--x", "0.1"}).rc.has_value());
  EXPECT_EQ(d, 0.1);
}

TEST(CliParse, HelpUnknownOptionsStrayArgumentsAndRepeats) {
  int x = 3;
  const Outcome help = run(&x, plv::cli::integer(1, 9), {"--help"});
  EXPECT_EQ(help.rc, 0);
  EXPECT_NE(help.out.find("--x INT:1..9=3"), std::string::npos) << help.out;  // range and default
  EXPECT_NE(help.out.find("the value"), std::string::npos);
  EXPECT_TRUE(help.err.empty());
  EXPECT_EQ(run(&x, plv::cli::integer(1, 9), {"-h"}).rc, 0);
  const Outcome unknown = run(&x, plv::cli::integer(1, 9), {"--y", "1"});
  EXPECT_EQ(unknown.rc, 2);
  EXPECT_NE(unknown.err.find("--y"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("Run 'prog --help'"), std::string::npos) << unknown.err;
  EXPECT_EQ(run(&x, plv::cli::integer(1, 9), {"stray"}).rc, 2);
  EXPECT_EQ(run(&x, plv::cli::integer(1, 9), {"--x", "1", "--x", "2"}).rc, 2);
  EXPECT_EQ(run(&x, plv::cli::integer(1, 9), {"--x"}).rc, 2);
  EXPECT_FALSE(run(&x, plv::cli::integer(1, 9), {"--x=4"}).rc.has_value());
  EXPECT_EQ(x, 4);
  EXPECT_FALSE(run(&x, plv::cli::integer(1, 9), {}).rc.has_value());
}

TEST(CliParse, UnrecognisedArgumentsAreNamedEvenWhenSomethingElseIsWrongToo) {
  CLI::App app{"test program", "prog"};
  plv::cli::setup(app);
  std::string out_dir;
  app.add_option("--out", out_dir, "output")->required();
  const char* argv[] = {"prog", "--outt", "d"};
  std::ostringstream out, err;
  EXPECT_EQ(plv::cli::parse(app, 3, argv, out, err), 2);
  EXPECT_NE(err.str().find("prog: The following arguments were not expected: --outt d"), std::string::npos)
      << err.str();
  EXPECT_NE(err.str().find("prog: --out is required"), std::string::npos) << err.str();
}

// Attached with ->check() (a copy, so no canonical rewrite), integers are still read right: the
// spellings strtol(base 0) would read differently are refused.
TEST(CliValidators, IntegersAreRightEvenThroughCheck) {
  std::mt19937_64 rng(15);
  for (int i = 0; i < 2000; ++i) {
    const std::string s = random_token(rng);
    CLI::App app{"test program", "prog"};
    plv::cli::setup(app);
    long long x = 7;
    app.add_option("--x", x, "the value")->check(plv::cli::integer(-50, 1000));
    const char* argv[] = {"prog", "--x", s.c_str()};
    std::ostringstream out, err;
    const auto rc = plv::cli::parse(app, 3, argv, out, err);
    long long want = 0;
    const bool ok = ref_integer(s, -50, 1000, &want);
    ASSERT_EQ(!rc.has_value(), ok) << "'" << s << "': " << err.str();
    if (ok) {
      EXPECT_EQ(x, want) << s;
    }
  }
}

TEST(CliParse, HelpIsWrapped) {
  CLI::App app{std::string(300, 'a') + " " + std::string(20, 'b'), "prog"};
  plv::cli::setup(app);
  std::string s;
  std::string desc;
  for (int i = 0; i < 60; ++i) desc += "word" + std::to_string(i) + " ";
  app.add_option("--s", s, desc);
  const char* argv[] = {"prog", "--help"};
  std::ostringstream out, err;
  ASSERT_EQ(plv::cli::parse(app, 2, argv, out, err), 0);
  std::istringstream lines(out.str());
  std::string line, all;
  while (std::getline(lines, line)) {
    // A single word longer than the line stays whole; every other line fits in 110 columns.
    if (line.find(std::string(300, 'a')) == std::string::npos) {
      EXPECT_LE(line.size(), 110U) << line;
    }
    all += line + " ";
  }
  for (int i = 0; i < 60; ++i) EXPECT_NE(all.find("word" + std::to_string(i) + " "), std::string::npos) << i;
}

}  // namespace
