#pragma once
// Sizes of the concurrency stress tests: large on a plain host build, smaller where every memory access
// is instrumented (sanitizers) or emulated (qemu-aarch64), to keep each test executable well under 20 s
// on the host and 2 min under the emulator.
#include <cstddef>

namespace plv::platform::test {
#if defined(PLV_UNDER_EMULATOR) || defined(PLV_SANITIZE_THREAD) || defined(PLV_SANITIZE_ADDRESS)
inline constexpr std::size_t kStressScale = 1;
#else
inline constexpr std::size_t kStressScale = 10;
#endif
}  // namespace plv::platform::test
