#pragma once
// Cache-line geometry and a spin-wait hint shared by the lock-free structures.
#include <cstddef>

namespace plv::platform {

/// Separation used between data written by different threads. 128 bytes rather than the 64-byte line:
/// x86's adjacent-line prefetcher pulls line pairs, and several aarch64 cores (Neoverse, Apple) use
/// 128-byte granules for coherence. (std::hardware_destructive_interference_size is not used: GCC
/// warns that its value may differ between translation units built with different -mtune.)
inline constexpr std::size_t kFalseSharingRange = 128;

/// A hint inside busy-wait loops (x86 PAUSE, ARM YIELD); never a substitute for blocking.
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
  asm volatile("yield" ::: "memory");
#endif
}

}  // namespace plv::platform
