#pragma once
// Heap-allocation counter for proving that code allocates nothing (tests) and for counting what a
// library allocates (benchmarks). Linking plv::alloc_counter replaces the program's global operator
// new / delete (plain, array, aligned) and, outside sanitizer builds on glibc, interposes malloc,
// calloc, realloc, aligned_alloc and posix_memalign, so C-level and library-internal allocations
// (Eigen's aligned_malloc, OpenCV's fastMalloc) are seen too. Under Clang's ThreadSanitizer, whose
// runtime owns operator new, it counts through the sanitizer's allocation hooks (every C and C++
// allocation, once). Opt-in: only programs that link the
// library get the replacements. start() / stop() count process-wide (all threads) while enabled;
// thread_total() counts the calling thread's own allocations since it began, always (take two
// readings on that thread and subtract).
//
//   plv::platform::alloc_counter::start();   ... code under test ...
//   const long n = plv::platform::alloc_counter::stop();
//
// A C++ allocation is counted by operator new and, where malloc is interposed, again by malloc (once
// under the sanitizer's hooks): compare
// counts against zero or against each other, not against an exact number of C++ allocations.
namespace plv::platform::alloc_counter {

/// Reset the count to zero and start counting.
void start();
/// Stop counting; returns the count since start().
long stop();
/// Count so far (counting may still be on).
long count();
/// Allocations made by the calling thread since it started (independent of start / stop).
long thread_total();
/// True if malloc & co. are counted: interposed, or seen by Clang ThreadSanitizer's allocation hooks
/// (false in the other sanitizer builds, which own the C allocator).
bool hooks_malloc();
/// The count of one known allocation, `new std::vector<int>(100)` (two C++ allocations, each counted
/// again by malloc where it is interposed), made between start() and stop() and kept through a volatile
/// pointer, so that no compiler may elide it (Clang drops an unobserved new/delete pair): a test that
/// expects zero allocations first checks that this is at least 2, i.e. that the counter is live.
long probe();

}  // namespace plv::platform::alloc_counter
