// The front end's own code allocates nothing per frame: global operator new / delete and (outside
// sanitizer builds) malloc / calloc / realloc are replaced by counting versions, and the descriptor,
// the line matcher and the VP estimator run on warm objects with the counters on. (OpenCV's calls in
// the point tracker and the LSD detector do allocate internally; plv_frontend_bench counts those and
// docs/frontend.md lists them.)
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "plv/frontend/line_descriptor.hpp"
#include "plv/frontend/line_matcher.hpp"
#include "plv/frontend/vanishing_points.hpp"
#include "synthetic_image.hpp"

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
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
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
}
#endif

namespace {

using namespace plv::frontend;

TEST(NoAlloc, CountersWork) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2);
}

TEST(NoAlloc, DescriptorMatcherAndVpsAllocateNothing) {
  const cv::Mat img = test::textured_image(640, 480, 21);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(40, 600), uy(40, 440), ua(0, 6.28);
  constexpr int kN = 80;
  static std::array<Segment, kN> segs;
  static std::array<LineDescriptor, kN> desc_prev, desc_cur;
  static std::array<Eigen::Vector2d, kN> us, ue;
  static std::array<double, kN> w;
  static std::array<int, kN> match, assoc;
  for (int i = 0; i < kN; ++i) {
    const Eigen::Vector2d c(ux(rng), uy(rng));
    const Eigen::Vector2d d(std::cos(ua(rng)), std::sin(ua(rng)));
    segs[i].s = c - 20 * d;
    segs[i].e = c + 20 * d;
    segs[i].length = 40;
    us[i] = (segs[i].s - Eigen::Vector2d(320, 240)) / 460.0;
    ue[i] = (segs[i].e - Eigen::Vector2d(320, 240)) / 460.0;
    w[i] = 40;
  }
  // Manhattan-ish lines so that the VP estimator runs its full path (hypotheses, refinement, tracking).
  for (int i = 0; i < 30; ++i) {
    const double y = -0.3 + 0.02 * i;
    us[i] = {-0.2, y};
    ue[i] = {0.2, y + 0.001 * i};
  }
  VanishingPointEstimator vp;
  VpResult r;
  const LineMatcherConfig mc;
  for (int warm = 0; warm < 2; ++warm) {
    for (int i = 0; i < kN; ++i) compute_line_descriptor(img, segs[i], &desc_prev[i]);
    vp.estimate(us.data(), ue.data(), w.data(), kN, nullptr, &r, assoc.data());
  }
  g_allocations = 0;
  g_counting = true;
  for (int frame = 0; frame < 20; ++frame) {
    for (int i = 0; i < kN; ++i) compute_line_descriptor(img, segs[i], &desc_cur[i]);
    match_lines(segs.data(), desc_prev.data(), kN, segs.data(), desc_cur.data(), kN, mc, match.data());
    vp.estimate(us.data(), ue.data(), w.data(), kN, nullptr, &r, assoc.data());
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(r.num_vps, 0);  // the work was real
  int matched = 0;
  for (int m : match) matched += m >= 0;
  EXPECT_GT(matched, kN / 2);
}

}  // namespace
