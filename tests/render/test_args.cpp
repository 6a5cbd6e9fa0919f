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
}

}  // namespace
}  // namespace plv::render
