// The one instantiation of the robot's filter window (Filter<kRobotWindow>, robot_window.hpp): every other
// translation unit sees `extern template class Filter<kRobotWindow>;` in filter.hpp and links against this
// one (CI build time: an instantiation costs ~35 s of CPU at -O3 and more under the sanitizers). Only this
// file includes the bodies (filter_impl.hpp).
#include "plv/estimator/filter_impl.hpp"

namespace plv {
static_assert(kRobotWindow == 20, "the file name names the window: rename filter_20.cpp with it");
template class Filter<kRobotWindow>;
}  // namespace plv
