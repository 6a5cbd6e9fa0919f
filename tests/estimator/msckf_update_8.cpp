// The one instantiation of the tests' 8-clone update (msckf_update_8.hpp).
// GCC 12 at -O3 reports "iteration 2305843009213693951 invokes undefined behavior" inside Eigen's
// row-major matrix-vector product (BlasUtil.h) once these fixed sizes are propagated into it: a false
// positive of -Waggressive-loop-optimizations (the loop runs to the matrix's column count).
#if defined(__GNUC__) && !defined(__clang__)  // a GCC warning (host-debug builds with Clang)
#pragma GCC diagnostic ignored "-Waggressive-loop-optimizations"
#endif

#include "msckf_update_8.hpp"

#include "plv/estimator/msckf_update_impl.hpp"

namespace plv {
using Update8 = MsckfUpdate<test::kUpdateWindow, test::kUpdateDim>;
using PMap8 = linalg::Buffer<test::kUpdateDim, test::kUpdateDim>::MapT;

template class MsckfUpdate<test::kUpdateWindow, test::kUpdateDim>;
// The member templates the tests call, with the covariance map they pass (Buffer::m()); a class
// instantiation does not include member templates.
template Update8::TrackResult Update8::add_track<PMap8>(ErrorForm, const PointTrack<test::kUpdateWindow>&,
                                                        const std::array<CameraClone, test::kUpdateWindow>&,
                                                        const PMap8&, linalg::GemmWorkspace&);
template Update8::LineTrackResult Update8::add_line_track<PMap8>(ErrorForm, LineErrorForm,
                                                                 const LineTrack<test::kUpdateWindow>&,
                                                                 const std::array<CameraClone, test::kUpdateWindow>&,
                                                                 const PMap8&, bool);
template bool Update8::apply<PMap8>(PMap8&&, linalg::GemmWorkspace&, Vec<test::kUpdateDim>&);
}  // namespace plv
