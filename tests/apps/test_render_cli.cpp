// plv_render's real command-line parser (apps/render/render_cli.cpp), in-process: good and bad arguments.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "render_cli.hpp"

namespace plv::render {
namespace {

struct Parsed {
  std::optional<int> rc;
  RenderArgs args;
  std::string out, err;
};

Parsed parse(std::vector<const char*> a) {
  a.insert(a.begin(), "plv_render");
  Parsed p;
  std::ostringstream out, err;
  p.rc = parse_render_command_line(static_cast<int>(a.size()), a.data(), &p.args, out, err);
  p.out = out.str();
  p.err = err.str();
  return p;
}

TEST(RenderCli, GoodArguments) {
  Parsed p = parse({"--out", "d", "--seconds", "2.5", "--seed", "18446744073709551615", "--threads", "3", "--force"});
  ASSERT_FALSE(p.rc.has_value()) << p.err;
  EXPECT_EQ(p.args.out, "d");
  EXPECT_EQ(p.args.seconds, 2.5);
  EXPECT_EQ(p.args.seed, 18446744073709551615ULL);
  EXPECT_EQ(p.args.threads, 3);
  EXPECT_TRUE(p.args.force);
  p = parse({"--out", "d"});
  ASSERT_FALSE(p.rc.has_value()) << p.err;
  EXPECT_EQ(p.args.seconds, 30.0);
  EXPECT_EQ(p.args.seed, 1U);
  EXPECT_EQ(p.args.threads, 0);  // all hardware threads
  EXPECT_FALSE(p.args.force);
  EXPECT_EQ(p.args.trajectory.shape, TrajectoryShape::kSines);
  EXPECT_EQ(p.args.trajectory.rest_s, 1.0);
  EXPECT_EQ(p.args.trajectory.ramp_s, 1.5);
  p = parse({"--out=d", "--seconds=3600"});
  ASSERT_FALSE(p.rc.has_value()) << p.err;
  EXPECT_EQ(p.args.seconds, 3600.0);
  p = parse({"--out", "d", "--shape", "orbit", "--rest", "0", "--ramp", "0"});
  ASSERT_FALSE(p.rc.has_value()) << p.err;
  EXPECT_EQ(p.args.trajectory.shape, TrajectoryShape::kOrbit);
  EXPECT_EQ(p.args.trajectory.rest_s, 0.0);
  EXPECT_EQ(p.args.trajectory.ramp_s, 0.0);
  p = parse({"--out", "d", "--shape=sines", "--rest=2.5", "--ramp=0.05"});
  ASSERT_FALSE(p.rc.has_value()) << p.err;
  EXPECT_EQ(p.args.trajectory.shape, TrajectoryShape::kSines);
  EXPECT_EQ(p.args.trajectory.rest_s, 2.5);
  EXPECT_EQ(p.args.trajectory.ramp_s, 0.05);
}

TEST(RenderCli, HelpListsEveryOptionWithItsDefault) {
  for (const char* h : {"--help", "-h"}) {
    const Parsed p = parse({h});
    EXPECT_EQ(p.rc, 0);
    for (const char* want : {"--out DIR REQUIRED", "--seconds S:(0, 3600]=30", "--seed N:0..2^64-1=1",
                             "--threads T:1..256", "all hardware threads", "--force",
                             "--shape SHAPE:{sines,orbit}=sines", "--rest S:[0, 3600]=1", "--ramp S:[0, 3600]=1.5"})
      EXPECT_NE(p.out.find(want), std::string::npos) << want << "\n" << p.out;
    EXPECT_TRUE(p.err.empty()) << p.err;
  }
}

TEST(RenderCli, BadArgumentsNameTheProblem) {
  const std::vector<std::pair<std::vector<const char*>, std::string>> cases = {
      {{}, "--out is required"},
      {{"--seconds", "3"}, "--out is required"},
      {{"--out"}, "--out: 1 required DIR missing"},
      {{"--out", ""}, "--out DIR is required"},
      {{"--out", "d", "--seconds"}, "--seconds: 1 required"},
      {{"--out", "d", "--seconds", "abc"}, "--seconds: 'abc' is not a finite number"},
      {{"--out", "d", "--seconds", "3s"}, "--seconds: '3s' is not a finite number"},
      {{"--out", "d", "--seconds", "nan"}, "--seconds: 'nan' is not a finite number"},
      {{"--out", "d", "--seconds", "0"}, "--seconds: '0' is outside (0, 3600]"},
      {{"--out", "d", "--seconds", "-1"}, "--seconds: '-1' is outside (0, 3600]"},
      {{"--out", "d", "--seconds", "4000"}, "--seconds: '4000' is outside (0, 3600]"},
      {{"--out", "d", "--seed", "-1"}, "--seed: '-1' is not a non-negative integer"},
      {{"--out", "d", "--seed", "18446744073709551616"}, "--seed: '18446744073709551616' is outside 0..2^64-1"},
      {{"--out", "d", "--seed", "1.5"}, "--seed: '1.5' is not a non-negative integer"},
      {{"--out", "d", "--threads", "0"}, "--threads: '0' is outside 1..256"},
      {{"--out", "d", "--threads", "x"}, "--threads: 'x' is not an integer"},
      {{"--out", "d", "--out", "e"}, "--out: At Most 1 required but received 2"},
      {{"--out", "d", "--frobnicate"}, "The following argument was not expected: --frobnicate"},
      {{"--out", "d", "extra"}, "The following argument was not expected: extra"},
      {{"--outt", "d"}, "The following arguments were not expected: --outt d"},
      {{"--out", "d", "--shape", "figure8"}, "--shape: figure8 not in {sines,orbit}"},
      {{"--out", "d", "--shape"}, "--shape: 1 required"},
      {{"--out", "d", "--rest", "-1"}, "--rest: '-1' is outside [0, 3600]"},
      {{"--out", "d", "--rest", "nan"}, "--rest: 'nan' is not a finite number"},
      {{"--out", "d", "--ramp", "4000"}, "--ramp: '4000' is outside [0, 3600]"},
      {{"--out", "d", "--ramp", "0.01"}, "--ramp: 0.01 is below 0.05 s"},
      {{"--out", "d", "--ramp", "0"}, "--ramp 0 (a start in full motion) needs --rest 0, got --rest 1"},
      {{"--out", "d", "--rest", "0.5", "--ramp", "0"},
       "--ramp 0 (a start in full motion) needs --rest 0, got --rest 0.5"},
  };
  for (const auto& c : cases) {
    const Parsed p = parse(c.first);
    EXPECT_EQ(p.rc, 2) << c.second;
    EXPECT_NE(p.err.find("plv_render: " + c.second), std::string::npos) << "got: " << p.err << "\nwanted: " << c.second;
    EXPECT_NE(p.err.find("plv_render --help"), std::string::npos) << p.err;
    EXPECT_TRUE(p.out.empty());
  }
}

}  // namespace
}  // namespace plv::render
