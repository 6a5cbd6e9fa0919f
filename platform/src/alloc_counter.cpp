#include "plv/platform/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

// These are the replacement allocation functions themselves: free() is the matching deallocator.
#if defined(__GNUC__) && !defined(__clang__)  // a GCC warning (host-debug builds with Clang)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
// Per thread, always on: a static-TLS counter (zero-initialised, in the executable), so touching it
// never allocates, even from inside malloc.
thread_local long t_allocations = 0;
inline void note_allocation() {
  ++t_allocations;
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace plv::platform::alloc_counter {
void start() {
  g_allocations.store(0);
  g_counting.store(true);
}
long stop() {
  g_counting.store(false);
  return g_allocations.load();
}
long count() { return g_allocations.load(); }
long thread_total() { return t_allocations; }
long probe() {
  start();
  std::vector<int>* volatile v = new std::vector<int>(100);
  const long n = stop();
  delete v;
  return n;
}
}  // namespace plv::platform::alloc_counter

#if defined(PLV_SANITIZE_THREAD) && defined(__clang__)
// Clang links ThreadSanitizer's runtime statically and whole, operator new/delete included, so the
// program cannot replace them (duplicate symbols). Count through the sanitizer's allocation hooks
// instead: its allocator calls them for every allocation, C and C++ alike, from the first one after
// static initialisation (each C++ allocation is counted once here, not twice).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void* /*p*/, std::size_t /*n*/) { note_allocation(); }
void on_free(const volatile void* /*p*/) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#else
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

#endif

#if !defined(PLV_SANITIZE_ADDRESS) && !defined(PLV_SANITIZE_THREAD) && defined(__GLIBC__)
// glibc exports its allocator as __libc_*; defining malloc & co. in the program interposes them.
// The parameters carry glibc's own (reserved) names: clang-tidy checks a definition's parameter
// names against the declaration in <stdlib.h>.
extern "C" {
void* __libc_malloc(std::size_t);                 // NOLINT(bugprone-reserved-identifier)
void* __libc_calloc(std::size_t, std::size_t);    // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void*, std::size_t);         // NOLINT(bugprone-reserved-identifier)
void* __libc_memalign(std::size_t, std::size_t);  // NOLINT(bugprone-reserved-identifier)
// NOLINTBEGIN(bugprone-reserved-identifier)
void* malloc(std::size_t __size) {
  note_allocation();
  return __libc_malloc(__size);
}
void* calloc(std::size_t __nmemb, std::size_t __size) {
  note_allocation();
  return __libc_calloc(__nmemb, __size);
}
void* realloc(void* __ptr, std::size_t __size) {
  note_allocation();
  return __libc_realloc(__ptr, __size);
}
void* aligned_alloc(std::size_t __alignment, std::size_t __size) {
  note_allocation();
  return __libc_memalign(__alignment, __size);
}
int posix_memalign(void** __memptr, std::size_t __alignment, std::size_t __size) {
  note_allocation();
  *__memptr = __libc_memalign(__alignment, __size);
  return *__memptr != nullptr ? 0 : 12;  // ENOMEM
}
// NOLINTEND(bugprone-reserved-identifier)
}
namespace plv::platform::alloc_counter {
bool hooks_malloc() { return true; }
}  // namespace plv::platform::alloc_counter
#elif defined(PLV_SANITIZE_THREAD) && defined(__clang__)
namespace plv::platform::alloc_counter {
bool hooks_malloc() { return g_hooks_installed > 0; }  // the sanitizer's hooks see malloc & co. too
}  // namespace plv::platform::alloc_counter
#else
namespace plv::platform::alloc_counter {
bool hooks_malloc() { return false; }
}  // namespace plv::platform::alloc_counter
#endif
