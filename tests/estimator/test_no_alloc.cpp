// Proves the estimator allocates nothing after construction: with plv::alloc_counter linked, global
// operator new / delete and (outside sanitizer builds, which own malloc) malloc & co. are counting
// versions; thousands of filter steps must not touch them. Also runs the filter on a thread whose
// stack is only 256 KiB and measures how much of it was used.
#include <gtest/gtest.h>
#include <pthread.h>

#include <cstdlib>
#include <cstring>

#include "circle_scenario.hpp"
#include "plv/platform/alloc_counter.hpp"

namespace plv {
namespace {

namespace alloc_counter = platform::alloc_counter;
using RobotFilter = Filter<kRobotWindow, 512>;

/// Points, lines and VPs: every update path the filter has.
FilterConfig full_config(const test::CircleScenario& sc, ErrorForm form) {
  FilterConfig cfg = sc.config(form);
  cfg.use_lines = true;
  cfg.use_vps = true;
  return cfg;
}

struct RunResult {
  long allocations = 0;
  std::uint64_t frames = 0;
  std::uint64_t tracks_used = 0;
  std::uint64_t lines_used = 0;
  std::uint64_t vp_rows = 0;
  Vec3 p_final = Vec3::Zero();
};

RunResult run_counted(ErrorForm form, double seconds) {
  const test::CircleScenario sc;
  auto f = std::make_unique<RobotFilter>(full_config(sc, form));  // construction may allocate ...
  RunResult out;
  test::run_circle(
      sc, *f, seconds, 3, [](RobotFilter&, double) {}, [] { alloc_counter::start(); });  // nothing after it may
  out.allocations = alloc_counter::stop();
  out.frames = f->stats().frames;
  out.tracks_used = f->stats().tracks_used;
  out.lines_used = f->stats().lines_used;
  out.vp_rows = f->stats().vp_rows;
  out.p_final = f->imu().p_I_in_G;
  return out;
}

TEST(NoAllocation, CounterSeesAllocations) {
  // The counter must be live, or the tests below could not fail.
  EXPECT_GE(alloc_counter::probe(), 2);
  if (alloc_counter::hooks_malloc()) {
    alloc_counter::start();
    void* volatile p = std::malloc(64);  // volatile: the malloc/free pair must not be elided
    const long c = alloc_counter::stop();
    std::free(p);
    EXPECT_EQ(c, 1);
  }
}

class NoAllocationForms : public ::testing::TestWithParam<ErrorForm> {};

TEST_P(NoAllocationForms, ThousandsOfFilterStepsAllocateNothing) {
  // 30 s: 6000 IMU propagations, 600 frames with clone, point, line and VP updates and marginalisation.
  const RunResult r = run_counted(GetParam(), 30.0);
  EXPECT_EQ(r.frames, 600u);
  EXPECT_GT(r.tracks_used, 1000u);
  EXPECT_GT(r.lines_used, 100u);
  EXPECT_GT(r.vp_rows, 500u);
  EXPECT_EQ(r.allocations, 0) << "heap allocations after construction";
}

INSTANTIATE_TEST_SUITE_P(BothForms, NoAllocationForms,
                         ::testing::Values(ErrorForm::kRightInvariant, ErrorForm::kStandard));

// Issue 14's recovery restarts a running filter with initialize() (its reset clears fixed buffers): the
// restart and the 10 s after it allocate nothing, and the filter tracks the truth again afterwards.
TEST_P(NoAllocationForms, RestartOfARunningFilterAllocatesNothing) {
  const test::CircleScenario sc;
  auto f = std::make_unique<RobotFilter>(full_config(sc, GetParam()));
  bool restarted = false;
  std::uint64_t tracks_at_restart = 0;
  test::run_circle(sc, *f, 20.0, 3, [&](RobotFilter& fl, double t) {
    if (!restarted && t >= 10.0) {
      restarted = true;
      tracks_at_restart = fl.stats().tracks_used;
      alloc_counter::start();
      fl.initialize(sc.truth(t), test::CircleScenario::initial_covariance());
    }
  });
  const long allocations = alloc_counter::stop();
  ASSERT_TRUE(restarted);
  EXPECT_EQ(allocations, 0) << "heap allocations in or after the restart";
  EXPECT_GT(f->stats().tracks_used, tracks_at_restart + 500u);
  // Back on the truth: within the scenario's usual 10 s drift (centimetres).
  EXPECT_LT((f->imu().p_I_in_G - sc.truth(20.0).p_I_in_G).norm(), 0.2);
}

struct ThreadJob {
  ErrorForm form;
  RunResult result;
};

void* thread_main(void* arg) {
  auto* job = static_cast<ThreadJob*>(arg);
  const test::CircleScenario sc;
  auto f = std::make_unique<RobotFilter>(full_config(sc, job->form));
  test::run_circle(sc, *f, 10.0, 3, [](RobotFilter&, double) {});
  job->result.frames = f->stats().frames;
  job->result.p_final = f->imu().p_I_in_G;
  return nullptr;
}

TEST(SmallStack, FilterRunsOnA256KiBThreadStack) {
#if defined(PLV_SANITIZE_ADDRESS)
  constexpr std::size_t kStack = 1024 * 1024;  // ASan's redzones inflate frames; the bound is checked in release
#else
  constexpr std::size_t kStack = 256 * 1024;
#endif
  // Our own stack memory, painted, so the high-water mark can be measured afterwards.
  void* mem = nullptr;
  ASSERT_EQ(posix_memalign(&mem, 4096, kStack), 0);
  std::memset(mem, 0xA5, kStack);
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  ASSERT_EQ(pthread_attr_setstack(&attr, mem, kStack), 0);
  ThreadJob job{ErrorForm::kRightInvariant, {}};
  pthread_t th;
  ASSERT_EQ(pthread_create(&th, &attr, &thread_main, &job), 0);
  pthread_join(th, nullptr);
  pthread_attr_destroy(&attr);
  std::size_t untouched = 0;
  const auto* bytes = static_cast<const unsigned char*>(mem);
  while (untouched < kStack && bytes[untouched] == 0xA5) ++untouched;
  std::free(mem);
  const std::size_t used = kStack - untouched;
  std::printf("filter thread stack high-water mark: %zu KiB of %zu KiB\n", used / 1024, kStack / 1024);
  EXPECT_EQ(job.result.frames, 200u);
  EXPECT_LT(used, kStack * 3 / 4);

  // Same result as on the main thread, to the bit.
  ThreadJob main_job{ErrorForm::kRightInvariant, {}};
  thread_main(&main_job);
  EXPECT_EQ(job.result.p_final, main_job.result.p_final);
}

}  // namespace
}  // namespace plv
