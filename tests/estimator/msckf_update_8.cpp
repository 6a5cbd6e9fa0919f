// The one instantiation of the tests' 8-clone update (msckf_update_8.hpp).
// GCC 12 at -O3 reports "iteration 2305843009213693951 invokes undefined behavior" inside Eigen's
// row-major matrix-vector product (BlasUtil.h) once these fixed sizes are propagated into it: a false
// positive of -Waggressive-loop-optimizations (the loop runs to the matrix's column count).
#pragma GCC diagnostic ignored "-Waggressive-loop-optimizations"

#include "msckf_update_8.hpp"

#include "plv/estimator/msckf_update_impl.hpp"

namespace plv {
template class MsckfUpdate<test::kUpdateWindow, test::kUpdateDim>;
}  // namespace plv
