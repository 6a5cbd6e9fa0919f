// Proves the estimator allocates nothing after construction: global operator new / delete and
// (outside sanitizer builds, which own malloc) malloc / calloc / realloc are replaced by counting
// versions; thousands of filter steps must not touch them. Also runs the filter on a thread whose
// stack is only 256 KiB and measures how much of it was used.
#include <gtest/gtest.h>
#include <pthread.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>

#include "circle_scenario.hpp"

// These are the replacement allocation functions themselves: free() is the matching deallocator.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

void* operator new(std::size_t n) {
  note_allocation();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t al) {
  note_allocation();
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__) && defined(__GLIBC__)
// glibc exports its allocator as __libc_*; interposing malloc itself also catches C-level and
// Eigen-internal allocations (Eigen's aligned_malloc calls std::malloc).
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  note_allocation();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  note_allocation();
  return __libc_memalign(a, n);
}
}
#define PLV_MALLOC_HOOKED 1
#endif

namespace plv {
namespace {

using F20 = Filter<20, 512>;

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
  auto f = std::make_unique<F20>(full_config(sc, form));  // construction may allocate ...
  RunResult out;
  g_allocations = 0;
  test::run_circle(
      sc, *f, seconds, 3, [](F20&, double) {}, [] { g_counting = true; });  // nothing after it may
  g_counting = false;
  out.allocations = g_allocations.load();
  out.frames = f->stats().frames;
  out.tracks_used = f->stats().tracks_used;
  out.lines_used = f->stats().lines_used;
  out.vp_rows = f->stats().vp_rows;
  out.p_final = f->imu().p_I_in_G;
  return out;
}

TEST(NoAllocation, CounterSeesAllocations) {
  // The counter must be live, or the tests below could not fail.
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2);
#ifdef PLV_MALLOC_HOOKED
  g_allocations = 0;
  g_counting = true;
  void* p = std::malloc(64);
  g_counting = false;
  std::free(p);
  EXPECT_EQ(g_allocations.load(), 1);
#endif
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

struct ThreadJob {
  ErrorForm form;
  RunResult result;
};

void* thread_main(void* arg) {
  auto* job = static_cast<ThreadJob*>(arg);
  const test::CircleScenario sc;
  auto f = std::make_unique<F20>(full_config(sc, job->form));
  test::run_circle(sc, *f, 10.0, 3, [](F20&, double) {});
  job->result.frames = f->stats().frames;
  job->result.p_final = f->imu().p_I_in_G;
  return nullptr;
}

TEST(SmallStack, FilterRunsOnA256KiBThreadStack) {
#if defined(__SANITIZE_ADDRESS__)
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
