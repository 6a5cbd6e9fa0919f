// plv_render's command line: good and bad arguments.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "plv/render/render_args.hpp"

namespace plv::render {
namespace {

bool parse(std::vector<const char*> a, RenderArgs* out, std::string* err) {
  a.insert(a.begin(), "plv_render");
  return parse_render_args(static_cast<int>(a.size()), a.data(), out, err);
}

TEST(RenderArgs, GoodArguments) {
  RenderArgs a;
  std::string err;
  ASSERT_TRUE(parse({"--out", "d", "--seconds", "2.5", "--seed", "18446744073709551615", "--threads", "3", "--force"},
                    &a, &err))
      << err;
  EXPECT_EQ(a.out, "d");
  EXPECT_EQ(a.seconds, 2.5);
  EXPECT_EQ(a.seed, 18446744073709551615ULL);
  EXPECT_EQ(a.threads, 3);
  EXPECT_TRUE(a.force);
  ASSERT_TRUE(parse({"--out", "d"}, &a, &err));
  EXPECT_EQ(a.seconds, 30.0);
  EXPECT_EQ(a.seed, 1U);
  ASSERT_TRUE(parse({"--help"}, &a, &err));
  EXPECT_TRUE(a.help);
}

TEST(RenderArgs, BadArgumentsNameTheProblem) {
  const std::vector<std::pair<std::vector<const char*>, std::string>> cases = {
      {{}, "--out DIR is required"},
      {{"--seconds", "3"}, "--out DIR is required"},
      {{"--out"}, "--out needs a value"},
      {{"--out", "d", "--seconds"}, "--seconds needs a value"},
      {{"--out", "d", "--seconds", "abc"}, "--seconds: 'abc' is not a number"},
      {{"--out", "d", "--seconds", "3s"}, "--seconds: '3s' is not a number"},
      {{"--out", "d", "--seconds", "nan"}, "--seconds: 'nan' is not a number"},
      {{"--out", "d", "--seconds", "0"}, "outside (0, 3600]"},
      {{"--out", "d", "--seconds", "-1"}, "outside (0, 3600]"},
      {{"--out", "d", "--seconds", "4000"}, "outside (0, 3600]"},
      {{"--out", "d", "--seed", "-1"}, "--seed: '-1' is not an unsigned 64-bit integer"},
      {{"--out", "d", "--seed", "18446744073709551616"}, "is not an unsigned 64-bit integer"},
      {{"--out", "d", "--seed", "1.5"}, "is not an unsigned 64-bit integer"},
      {{"--out", "d", "--threads", "0"}, "--threads: '0' is not an integer in 1..256"},
      {{"--out", "d", "--threads", "x"}, "--threads"},
      {{"--out", "d", "--out", "e"}, "--out given twice"},
      {{"--out", "--seconds"}, "--out needs a directory"},
      {{"--out", "d", "--frobnicate"}, "unknown option '--frobnicate'"},
  };
  for (const auto& c : cases) {
    RenderArgs a;
    a.out = "untouched";
    std::string err;
    EXPECT_FALSE(parse(c.first, &a, &err)) << c.second;
    EXPECT_NE(err.find(c.second), std::string::npos) << "got: " << err << "\nwanted: " << c.second;
    EXPECT_EQ(a.out, "untouched");
  }
}

}  // namespace
}  // namespace plv::render
