// plv_render's arguments: the checks core/render applies whatever parsed the command line
// (the parser itself, CLI11, is tested in tests/apps/test_render_cli.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "plv/render/render_args.hpp"
#include "plv/render/sequence.hpp"

namespace plv::render {
namespace {

RenderArgs good() {
  RenderArgs a;
  a.out = "d";
  return a;
}

TEST(RenderArgs, DefaultsAndLimitsAreValid) {
  std::string err;
  EXPECT_TRUE(validate_render_args(good(), &err)) << err;
  RenderArgs a = good();
  a.seconds = kMaxRenderSeconds;
  a.threads = kMaxRenderThreads;
  a.seed = std::numeric_limits<std::uint64_t>::max();
  EXPECT_TRUE(validate_render_args(a, &err)) << err;
  a.seconds = 1e-3;
  a.threads = 1;
  EXPECT_TRUE(validate_render_args(a, &err)) << err;
  // The shapes; a start in full motion; the rest and ramp limits.
  a.trajectory.shape = TrajectoryShape::kOrbit;
  a.trajectory.rest_s = 0.0;
  a.trajectory.ramp_s = 0.0;
  EXPECT_TRUE(validate_render_args(a, &err)) << err;
  a.trajectory.rest_s = kMaxRenderSeconds;
  a.trajectory.ramp_s = kMinRampSeconds;
  EXPECT_TRUE(validate_render_args(a, &err)) << err;
  a.trajectory.rest_s = 0.0;
  a.trajectory.ramp_s = kMaxRenderSeconds;
  EXPECT_TRUE(validate_render_args(a, &err)) << err;
}

TEST(RenderArgs, ShapeNames) {
  TrajectoryShape s = TrajectoryShape::kOrbit;
  EXPECT_TRUE(shape_from_string("sines", &s));
  EXPECT_EQ(s, TrajectoryShape::kSines);
  EXPECT_TRUE(shape_from_string("orbit", &s));
  EXPECT_EQ(s, TrajectoryShape::kOrbit);
  EXPECT_STREQ(to_string(TrajectoryShape::kSines), "sines");
  EXPECT_STREQ(to_string(TrajectoryShape::kOrbit), "orbit");
  for (const char* bad : {"", "Orbit", "sine", "orbit ", "figure8"}) {
    EXPECT_FALSE(shape_from_string(bad, &s)) << bad;
    EXPECT_EQ(s, TrajectoryShape::kOrbit) << bad;  // unchanged
  }
}

TEST(RenderArgs, BadValuesNameTheOption) {
  struct Case {
    RenderArgs a;
    std::string want;
  };
  std::vector<Case> cases;
  const auto with = [&](auto edit, const std::string& want) {
    RenderArgs a = good();
    edit(a);
    cases.push_back({a, want});
  };
  with([](RenderArgs& a) { a.out.clear(); }, "--out DIR is required");
  with([](RenderArgs& a) { a.seconds = 0.0; }, "--seconds: 0 is outside (0, 3600]");
  with([](RenderArgs& a) { a.seconds = -1.0; }, "--seconds: -1 is outside (0, 3600]");
  with([](RenderArgs& a) { a.seconds = 3600.5; }, "--seconds: 3600.5 is outside (0, 3600]");
  with([](RenderArgs& a) { a.seconds = std::nan(""); }, "--seconds: nan is outside");
  with([](RenderArgs& a) { a.seconds = std::numeric_limits<double>::infinity(); }, "--seconds: inf is outside");
  with([](RenderArgs& a) { a.threads = -1; }, "--threads: -1 is outside 1..256");
  with([](RenderArgs& a) { a.threads = 257; }, "--threads: 257 is outside 1..256");
  with([](RenderArgs& a) { a.trajectory.rest_s = -0.5; }, "--rest: -0.5 is outside [0, 3600]");
  with([](RenderArgs& a) { a.trajectory.rest_s = 3601.0; }, "--rest: 3601 is outside [0, 3600]");
  with([](RenderArgs& a) { a.trajectory.rest_s = std::nan(""); }, "--rest: nan is outside");
  with([](RenderArgs& a) { a.trajectory.ramp_s = -1.0; }, "--ramp: -1 is outside [0, 3600]");
  with([](RenderArgs& a) { a.trajectory.ramp_s = std::numeric_limits<double>::infinity(); }, "--ramp: inf is outside");
  with([](RenderArgs& a) { a.trajectory.ramp_s = 0.01; },
       "--ramp: 0.01 is below 0.05 s (one frame period; 0 for a start in");
  with([](RenderArgs& a) { a.trajectory.ramp_s = 0.0; },
       "--ramp 0 (a start in full motion) needs --rest 0, got --rest 1");
  for (const Case& c : cases) {
    std::string err;
    EXPECT_FALSE(validate_render_args(c.a, &err)) << c.want;
    EXPECT_NE(err.find(c.want), std::string::npos) << "got: " << err << "\nwanted: " << c.want;
  }
}

// What validate_render_args accepts, write_sequence's own check accepts too (one set of limits).
TEST(RenderArgs, LimitsAgreeWithTheSequenceWriter) {
  SequenceConfig c;
  c.seconds = kMaxRenderSeconds;
  c.threads = kMaxRenderThreads;
  std::string err;
  EXPECT_TRUE(validate(c, &err)) << err;
  c.seconds = std::nextafter(kMaxRenderSeconds, 1e9);
  EXPECT_FALSE(validate(c, &err));
  c.seconds = kMaxRenderSeconds;
  c.threads = kMaxRenderThreads + 1;
  EXPECT_FALSE(validate(c, &err));
  c.threads = kMaxRenderThreads;
  // Rest and ramp: every case validate_render_args accepts or refuses, the writer does too.
  struct RestRamp {
    double rest, ramp;
  };
  for (const RestRamp rr :
       {RestRamp{0.0, 0.0}, RestRamp{1.0, 1.5}, RestRamp{0.0, 1.5}, RestRamp{kMaxRenderSeconds, 0.05},
        RestRamp{1.0, 0.0}, RestRamp{0.0, 0.049}, RestRamp{-1e-9, 1.0}, RestRamp{0.0, 3600.5},
        RestRamp{std::nan(""), 1.0}, RestRamp{0.0, std::nan("")}}) {
    RenderArgs a = good();
    a.trajectory.rest_s = rr.rest;
    a.trajectory.ramp_s = rr.ramp;
    c.trajectory.rest_s = rr.rest;
    c.trajectory.ramp_s = rr.ramp;
    EXPECT_EQ(validate_render_args(a, &err), validate(c, &err)) << rr.rest << " " << rr.ramp;
  }
  c.trajectory = RoomTrajectoryConfig{};
  c.trajectory.shape = static_cast<TrajectoryShape>(7);
  EXPECT_FALSE(validate(c, &err));
  RenderArgs a = good();
  a.trajectory.shape = c.trajectory.shape;
  EXPECT_FALSE(validate_render_args(a, &err));
  EXPECT_NE(err.find("--shape: not one of sines, orbit"), std::string::npos) << err;
}

}  // namespace
}  // namespace plv::render
