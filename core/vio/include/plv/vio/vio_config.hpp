#pragma once
// The estimator and front-end configuration the VIO system runs with, derived from the sensors'
// calibration and the variant. One place, so every program and test (replay, threaded runtime, live)
// uses the same.
#include "plv/estimator/config.hpp"
#include "plv/frontend/frontend.hpp"
#include "plv/vio/calibration.hpp"
#include "plv/vio/variant.hpp"

namespace plv::vio {

/// IMU noise from the calibration (bias random walks inflated for flight, see vio_config.cpp), T_I_C
/// from the camera's, measurement sigmas in pixels scaled by the focal length; the variant picks the
/// error form and the measurements.
FilterConfig filter_config(const Calibration& calib, const Variant& v);

/// Front-end settings for the variant (lines and VPs only where the variant uses them).
plv::frontend::FrontendConfig frontend_config(const Variant& v);

}  // namespace plv::vio
