// The programs' command lines, run as the shell runs them: --help lists every option (exit 0),
// unknown options, stray arguments and bad values are refused with exit status 2 and a message naming
// the option. Program paths come from CMake ($<TARGET_FILE:...>); a program not built is skipped.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "program_paths.hpp"
#include "run_program.hpp"

namespace {

using plv::test::ProgramResult;
using plv::test::run_program;

struct BadCase {
  std::vector<std::string> args;
  std::string message;  ///< must appear in stderr
};

struct Program {
  const char* name;
  const char* path;                   ///< nullptr: not built in this configuration
  std::vector<std::string> options;   ///< every option, each must be in --help
  std::vector<std::string> defaults;  ///< "option...=default" fragments --help must show
  std::vector<BadCase> bad;
};

void PrintTo(const Program& p, std::ostream* os) { *os << p.name; }

const std::string kMissing = "/nonexistent-plv-test-path/x";

std::vector<Program> programs() {
  return {
      {"plv_render",
       PLV_APP_PLV_RENDER,
       {"--out", "--seconds", "--seed", "--shape", "--rest", "--ramp", "--threads", "--force"},
       {"--seconds S:(0, 3600]=30", "--seed N:0..2^64-1=1", "--shape SHAPE:{sines,orbit}=sines", "--rest S:[0, 3600]=1",
        "--ramp S:[0, 3600]=1.5"},
       {{{"--out", "d", "--seconds", "abc"}, "--seconds: 'abc' is not a finite number"},
        {{"--out", "d", "--shape", "lawnmower"}, "--shape: lawnmower not in {sines,orbit}"},
        {{"--out", "d", "--ramp", "0"}, "--ramp 0 (a start in full motion) needs --rest 0"},
        {{"--out", "d", "--threads", "-1"}, "--threads: '-1' is outside 1..256"},
        {{"--seconds", "3"}, "--out is required"}}},
      {"plv_sim",
       PLV_APP_PLV_SIM,
       {"--runs", "--variants", "--seed", "--loops", "--threads", "--init", "--out", "--quiet"},
       {"--runs M:1..100000=30", "=msckf,iekf,plv-msckf,plv-iekf", "--loops L:1..1000=10", "--threads T:1..256=2",
        "=per-form", "--out DIR=out/sim"},
       {{{"--runs", "abc"}, "--runs: 'abc' is not an integer"},
        {{"--runs", "-1"}, "--runs: '-1' is outside 1..100000"},
        {{"--seed", "-1"}, "--seed: '-1' is not a non-negative integer"},
        {{"--variants", "msckf,foo"}, "--variants: unknown variant 'foo'"},
        {{"--init", "x"}, "--init: x not in {per-form,common}"}}},
      {"plv_eval",
       PLV_APP_PLV_EVAL,
       {"--est", "--gt"},
       {},
       {{{"--est", kMissing, "--gt", "/"}, "--est: File does not exist"},
        {{"--est", "/dev/null", "--gt", kMissing}, "--gt: Path does not exist"},
        {{"--gt", "/"}, "--est is required"}}},
      {"plv_frontend_bench",
       PLV_APP_PLV_FRONTEND_BENCH,
       {"--seq",          "--no-prior",         "--no-lines",
        "--no-vps",       "--frames",           "--alloc-breakdown",
        "--png",          "--png-from",         "--png-to",
        "--max-points",   "--redetect-below",   "--klt-levels",
        "--klt-window",   "--klt-iterations",   "--lsd-level",
        "--max-lines",    "--lsd-quant",        "--opencv-lsd",
        "--no-merge",     "--rematch-distance", "--rematch-perp",
        "--max-perp",     "--max-misses",       "--min-length",
        "--desc-samples", "--vp-hypotheses"},
       {"--max-points N:1..256=150", "--klt-window PX:3..255=11", "--lsd-level L:0..3=2"},
       {{{"--frames", "abc"}, "--frames: 'abc' is not an integer"},
        {{"--frames", "-1"}, "--frames: '-1' is outside 1.."},
        {{"--max-points", "0"}, "--max-points: '0' is outside 1..256"},
        {{"--lsd-quant", "nan"}, "--lsd-quant: 'nan' is not a finite number"},
        {{"--seq", kMissing}, "--seq: Directory does not exist"},
        {{"--png-from", "9", "--png-to", "3"}, "--png-to 3 is before --png-from 9"}}},
      {"plv_can_imu_sender",
       PLV_APP_PLV_CAN_IMU_SENDER,
       {"--iface", "--csv", "--fd", "--base-id", "--speed", "--max"},
       {"--iface IF=vcan0", "--base-id ID:0x0..0x7F7=0x100", "--speed X:> 0=1"},
       {{{"--csv", "/dev/null", "--speed", "0"}, "--speed: '0' is not > 0"},
        {{"--csv", "/dev/null", "--speed", "fast"}, "--speed: 'fast' is not a finite number"},
        {{"--csv", "/dev/null", "--base-id", "0x800"}, "--base-id: '0x800' is outside 0x0..0x7F7"},
        {{"--csv", "/dev/null", "--max", "-1"}, "--max: '-1' is outside 1.."},
        {{"--csv", "/dev/null", "--iface", "a-name-longer-than-15"}, "--iface: 'a-name-longer-than-15' is not"},
        {{"--csv", kMissing}, "--csv: File does not exist"},
        {{"--fd"}, "--csv is required"}}},
      {"platform_check",
       PLV_APP_PLATFORM_CHECK,
       {"--loops", "--interval-us", "--prio", "--cpu", "--no-mlock", "--skip-normal"},
       {"--loops N:1..2^64-1=10000", "--interval-us U:1..10000000=1000", "--prio P:0..99=80", "--cpu C:-1..1023=-1"},
       {{{"--loops", "0"}, "--loops: '0' is outside 1..2^64-1"},
        {{"--interval-us", "1ms"}, "--interval-us: '1ms' is not an integer"},
        {{"--prio", "100"}, "--prio: '100' is outside 0..99"},
        {{"--loops", "18446744073709551615"},
         "--loops 18446744073709551615 of --interval-us 1000: longer than 292 years"}}},
      {"plv_replay",
       PLV_APP_PLV_REPLAY,
       {"--dataset", "--variant", "--init", "--start", "--realtime", "--out", "--max-frames"},
       {"--variant TEXT:{msckf,iekf,pl-msckf,pl-iekf,plv-msckf,plv-iekf}=plv-iekf",
        "--init TEXT:{auto,static,dynamic,gt}=auto", "--start FLOAT:>= 0=0", "--out TEXT=plv_replay_out",
        "--max-frames INT:0..2147483647=0"},
       {{{"--dataset", "/", "--max-frames", "abc"}, "--max-frames: 'abc' is not an integer"},
        {{"--dataset", "/", "--max-frames", "-1"}, "--max-frames: '-1' is outside 0..2147483647"},
        {{"--dataset", "/", "--start", "-1"}, "--start: '-1' is not >= 0"},
        {{"--dataset", "/", "--variant", "plv-ekf"}, "--variant: plv-ekf not in {"},
        {{"--dataset", "/", "--init", "vicon"}, "--init: vicon not in {auto,static,dynamic,gt}"},
        {{"--dataset", kMissing}, "--dataset: Directory does not exist"},
        {{"--max-frames", "1"}, "--dataset is required"}}},
      {"plv_latency",
       PLV_APP_PLV_LATENCY,
       {"--dataset", "--variant", "--init", "--start", "--max-frames", "--fast", "--stress", "--rt", "--pin",
        "--rate-hz", "--jitter-interval-us", "--decode-at-release", "--predecode", "--out"},
       {"--init TEXT:{auto,static,dynamic,gt}=auto", "--rate-hz FLOAT:> 0=200", "--jitter-interval-us FLOAT:>= 1=1000",
        "--stress INT:0..2147483647=0", "--out TEXT=plv_latency_out"},
       {{{"--dataset", "/", "--rate-hz", "0"}, "--rate-hz: '0' is not > 0"},
        {{"--dataset", "/", "--jitter-interval-us", "0.5"}, "--jitter-interval-us: '0.5' is not >= 1"},
        {{"--dataset", "/", "--stress", "-1"}, "--stress: '-1' is outside 0..2147483647"},
        {{"--dataset", "/", "--max-frames", "abc"}, "--max-frames: 'abc' is not an integer"},
        {{"--fast"}, "--dataset is required"}}},
      {"plv_live",
       PLV_APP_PLV_LIVE,
       {"--record", "--record-only", "--duration", "--out", "--variant", "--init", "--rate-hz", "--rt", "--pin",
        "--no-jitter"},
       {"--init TEXT:{auto,static,dynamic}=auto", "--duration FLOAT:> 0 ", "--rate-hz FLOAT:>= 1 "},
       {{{"/dev/null", "--duration", "0"}, "--duration: '0' is not > 0"},
        {{"/dev/null", "--rate-hz", "0.5"}, "--rate-hz: '0.5' is not >= 1"},
        {{"/dev/null", "--init", "gt"}, "--init: gt not in {auto,static,dynamic}"},
        {{kMissing}, "config: File does not exist"},
        {{"--rt"}, "config is required"}}},
  };
}

class CommandLine : public ::testing::TestWithParam<Program> {
 protected:
  void SetUp() override {
    if (GetParam().path == nullptr) GTEST_SKIP() << GetParam().name << " is not built in this configuration";
  }
};

TEST_P(CommandLine, HelpListsEveryOptionAndItsDefault) {
  const Program& p = GetParam();
  for (const char* h : {"--help", "-h"}) {
    const ProgramResult r = run_program(p.path, {h});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find(std::string("Usage: ") + p.name + " [OPTIONS]"), std::string::npos) << r.out;
    for (const std::string& o : p.options) EXPECT_NE(r.out.find("  " + o + " "), std::string::npos) << o;
    for (const std::string& d : p.defaults) EXPECT_NE(r.out.find(d), std::string::npos) << d << "\n" << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
}

TEST_P(CommandLine, UnknownOptionsAndStrayArgumentsAreRefused) {
  const Program& p = GetParam();
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--no-such-option"}, {"-q"}, {"stray"}, {"--help-me"}, {p.options.front() + "x", "1"}}) {
    const ProgramResult r = run_program(p.path, args);
    EXPECT_EQ(r.status, 2) << args.front() << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(p.name) + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(args.front()), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST_P(CommandLine, BadValuesAreRefusedWithTheOptionNamed) {
  const Program& p = GetParam();
  for (const BadCase& c : p.bad) {
    const ProgramResult r = run_program(p.path, c.args);
    EXPECT_EQ(r.status, 2) << c.message << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(p.name) + ": " + c.message), std::string::npos)
        << "got: " << r.err << "\nwanted: " << c.message;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

INSTANTIATE_TEST_SUITE_P(Apps, CommandLine, ::testing::ValuesIn(programs()),
                         [](const ::testing::TestParamInfo<Program>& i) { return std::string(i.param.name); });

}  // namespace
