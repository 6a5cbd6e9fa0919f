// TUM files: round trip to the nanosecond, clear errors with file and line, and a fuzz-style test
// (random mutations of a valid file never crash and either parse or name the bad line).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "common/temp_dir.hpp"
#include "plv/estimator/so3.hpp"
#include "plv/eval/tum_io.hpp"

namespace plv::eval {
namespace {

Trajectory sample() {
  Trajectory t;
  for (int i = 0; i < 5; ++i) {
    StampedPose p;
    p.t_ns = 1403638538577829376LL + 50'000'000LL * i + 7;
    p.p_I_in_W = Vec3(0.1 * i, -2.0 + i, 3.25);
    p.R_W_I = so3::Exp(Vec3(0.1 * i, 0.2, -0.3));
    t.push_back(p);
  }
  return t;
}

std::string to_text(const Trajectory& t) {
  std::string s = "# comment\n";
  for (const StampedPose& p : t) s += format_tum_line(p) + "\n";
  return s;
}

TEST(TumIo, RoundTripKeepsNanosecondsAndPoses) {
  const Trajectory t = sample();
  Trajectory back;
  std::string err;
  ASSERT_TRUE(parse_tum(to_text(t), "x.tum", back, &err)) << err;
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(back[i].t_ns, t[i].t_ns);
    EXPECT_LT((back[i].p_I_in_W - t[i].p_I_in_W).norm(), 1e-8);
    EXPECT_LT((back[i].R_W_I - t[i].R_W_I).norm(), 1e-8);
  }
  // CRLF and blank lines are fine.
  std::string crlf;
  for (char c : to_text(t)) {
    if (c == '\n')
      crlf += "\r\n\r\n";
    else
      crlf += c;
  }
  ASSERT_TRUE(parse_tum(crlf, "crlf.tum", back, &err)) << err;
  EXPECT_EQ(back.size(), t.size());
  const plv::test::TempDir tmp;
  const std::string path = tmp.file("roundtrip.tum");
  ASSERT_TRUE(write_tum(path, t, &err)) << err;
  ASSERT_TRUE(read_tum(path, back, &err)) << err;
  EXPECT_EQ(back.back().t_ns, t.back().t_ns);
  EXPECT_FALSE(read_tum("/nonexistent/dir/x.tum", back, &err));
  EXPECT_NE(err.find("/nonexistent/dir/x.tum"), std::string::npos);
}

TEST(TumIo, BadLinesAreNamedWithTheirReason) {
  Trajectory t;
  std::string err;
  const auto expect_error = [&](const std::string& text, const std::string& what) {
    EXPECT_FALSE(parse_tum(text, "f.tum", t, &err)) << text;
    EXPECT_NE(err.find(what), std::string::npos) << err;
  };
  expect_error("1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 1\n", "f.tum:2: expected 8 fields");
  expect_error("1.0 0 0 0 0 0 0 1 9\n", "f.tum:1: more than 8 fields");
  expect_error("1.0 0 0 x 0 0 0 1\n", "f.tum:1: bad number 'x'");
  expect_error("1.0 0 0 nan 0 0 0 1\n", "bad number 'nan'");
  expect_error("1e9 0 0 0 0 0 0 1\n", "bad timestamp");
  expect_error("14037638538.5 0 0 0 0 0 0 1\n", "bad timestamp");  // 11 digits: beyond int64 ns
  expect_error("9223372036.0 0 0 0 0 0 0 1\n", "bad timestamp");
  expect_error("1.0 0 0 0 0 0 0 2\n", "quaternion norm");
  expect_error("2.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n", "f.tum:2: timestamp does not increase");
}

TEST(TumIo, FuzzedFilesNeverCrash) {
  const std::string good = to_text(sample());
  std::mt19937_64 rng(99);
  const std::string alphabet = "0123456789.-+eE #\n\r\tnaixNAI";
  int parsed = 0, rejected = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string s = good;
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng() % (s.size() + 1);
      switch (rng() % 4) {
        case 0: s.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;
        case 1:
          if (pos < s.size()) s.erase(pos, 1 + rng() % 8);
          break;
        case 2:
          if (pos < s.size()) s[pos] = static_cast<char>(rng() % 256);
          break;
        default: s.resize(pos); break;  // truncation
      }
    }
    Trajectory t;
    std::string err;
    if (parse_tum(s, "fuzz.tum", t, &err)) {
      ++parsed;
      for (const StampedPose& p : t) ASSERT_TRUE(p.R_W_I.allFinite() && p.p_I_in_W.allFinite());
    } else {
      ++rejected;
      ASSERT_EQ(err.rfind("fuzz.tum:", 0), 0u) << err;
    }
  }
  EXPECT_GT(parsed, 100);
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace plv::eval
