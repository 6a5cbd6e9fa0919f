// The dynamic initializer allocates nothing after construction and runs on a 256 KiB thread stack
// (the same checks as tests/estimator/test_no_alloc.cpp does for the filter).
#include <gtest/gtest.h>
#include <pthread.h>

#include <cstdlib>
#include <cstring>

#include "dynamic_init_test_util.hpp"
#include "plv/platform/alloc_counter.hpp"

namespace plv {
namespace {

namespace alloc_counter = platform::alloc_counter;
using init::DynamicInitializer;
using init::DynamicInitStatus;

TEST(DynamicInitNoAlloc, CounterSeesAllocations) { EXPECT_GE(alloc_counter::probe(), 2); }

TEST(DynamicInitNoAlloc, FeedingAndInitializingAllocateNothing) {
  const test::SimWindow w = test::simulate_window(test::WindowSpec{});
  auto di = std::make_unique<DynamicInitializer>(w.filter);  // construction may allocate, nothing after it
  alloc_counter::start();
  test::feed(*di, w, w.frame_t.back());
  int ok = 0;
  for (std::size_t k = 25; k < w.frame_t.size(); ++k)
    ok += di->try_initialize(w.frame_t[k]).status == DynamicInitStatus::kOk;
  const long n = alloc_counter::stop();
  EXPECT_GE(ok, 1);
  EXPECT_EQ(n, 0) << "heap allocations after construction";
}

struct Job {
  const test::SimWindow* w;
  init::DynamicInitResult result;
};

void* thread_main(void* arg) {
  auto* job = static_cast<Job*>(arg);
  auto di = std::make_unique<DynamicInitializer>(job->w->filter);
  test::feed(*di, *job->w, job->w->frame_t.back());
  job->result = di->try_initialize(job->w->frame_t.back());
  return nullptr;
}

TEST(DynamicInitSmallStack, RunsOnA256KiBThreadStack) {
#if defined(PLV_SANITIZE_ADDRESS)
  constexpr std::size_t kStack = 1024 * 1024;  // ASan's redzones inflate frames; the bound is checked in release
#else
  constexpr std::size_t kStack = 256 * 1024;
#endif
  const test::SimWindow w = test::simulate_window(test::WindowSpec{});
  void* mem = nullptr;
  ASSERT_EQ(posix_memalign(&mem, 4096, kStack), 0);
  std::memset(mem, 0xA5, kStack);
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  ASSERT_EQ(pthread_attr_setstack(&attr, mem, kStack), 0);
  Job job{&w, {}};
  pthread_t th;
  ASSERT_EQ(pthread_create(&th, &attr, &thread_main, &job), 0);
  pthread_join(th, nullptr);
  pthread_attr_destroy(&attr);
  std::size_t untouched = 0;
  const auto* bytes = static_cast<const unsigned char*>(mem);
  while (untouched < kStack && bytes[untouched] == 0xA5) ++untouched;
  std::free(mem);
  const std::size_t used = kStack - untouched;
  std::printf("dynamic initializer stack high-water mark: %zu KiB of %zu KiB\n", used / 1024, kStack / 1024);
  EXPECT_EQ(job.result.status, DynamicInitStatus::kOk);
  EXPECT_LT(used, kStack * 3 / 4);
  Job main_job{&w, {}};
  thread_main(&main_job);
  EXPECT_EQ(job.result.x0.v_I_in_G, main_job.result.x0.v_I_in_G);
  EXPECT_EQ(job.result.P0, main_job.result.P0);
}

}  // namespace
}  // namespace plv
