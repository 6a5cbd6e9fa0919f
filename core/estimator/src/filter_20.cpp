// The one instantiation of the robot's filter window (Filter<20>): every other translation unit
// sees `extern template class Filter<20>;` in filter.hpp and links against this one (CI build
// time: an instantiation costs ~35 s of CPU at -O3 and more under the sanitizers). Only this file
// includes the bodies (filter_impl.hpp).
#include "plv/estimator/filter_impl.hpp"

namespace plv {
template class Filter<20>;
}  // namespace plv
