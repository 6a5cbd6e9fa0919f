#pragma once
// The update over an 8-clone window, shared by the update tests (test_msckf_update.cpp,
// test_line_update.cpp). It is instantiated once, in msckf_update_8.cpp (library plv_test_update8),
// instead of in each test: an instantiation costs ~30 s of CPU at -O3 and more under the sanitizers,
// compiled once per CI preset.
#include "plv/estimator/msckf_update.hpp"

namespace plv {
namespace test {
inline constexpr int kUpdateWindow = 8;
inline constexpr int kUpdateDim = 15 + 6 * kUpdateWindow;
}  // namespace test

extern template class MsckfUpdate<test::kUpdateWindow, test::kUpdateDim>;
}  // namespace plv
