#pragma once
// The robot's sliding window: the number of camera clones of the filter the VIO system runs
// (plv::Filter<kRobotWindow>). Named once here: core/estimator/src/filter_20.cpp instantiates it, filter.hpp
// declares that instantiation extern, and the engine (core/vio) and the tests use this name. 20 clones at
// 20 Hz are one second of views, the window of the paper's EuRoC experiments (docs/estimator.md).

namespace plv {

inline constexpr int kRobotWindow = 20;

}  // namespace plv
