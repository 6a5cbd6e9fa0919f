#pragma once
// Builds where the tests run much slower than on a plain optimised host build: unoptimised (assertions
// on), AddressSanitizer or ThreadSanitizer instrumented, or under the qemu-aarch64 emulator. Tests that
// replay real clips run fewer frames there, or skip replays that take minutes, and say so.
namespace plv::test {
#if defined(PLV_UNDER_EMULATOR) || !defined(NDEBUG) || defined(PLV_SANITIZE_ADDRESS) || defined(PLV_SANITIZE_THREAD)
inline constexpr bool kSlowBuild = true;
#else
inline constexpr bool kSlowBuild = false;
#endif
}  // namespace plv::test
