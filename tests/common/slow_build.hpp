#pragma once
// Builds where the tests run much slower than on a plain optimised host build: unoptimised (assertions
// on), AddressSanitizer or ThreadSanitizer instrumented, or under the qemu-aarch64 emulator. Tests that
// replay real clips run fewer frames there, or skip replays that take minutes, and say so.
namespace plv::test {
#if defined(PLV_UNDER_EMULATOR) || !defined(NDEBUG) || defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSlowBuild = true;
#else
inline constexpr bool kSlowBuild = false;
#endif
}  // namespace plv::test
