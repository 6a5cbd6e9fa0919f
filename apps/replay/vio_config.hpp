#pragma once
// The estimator and front-end configuration a replay (and the live system) runs with, derived from the
// sequence's calibration files and the variant. One place, so every program and test uses the same.
#include "plv/drivers/euroc/dataset.hpp"
#include "plv/estimator/config.hpp"
#include "plv/frontend/frontend.hpp"
#include "plv/sim/monte_carlo.hpp"

namespace plv::replay {

/// IMU noise from imu0/sensor.yaml (bias random walks inflated for flight, see vio_config.cpp), T_I_C from
/// cam0/sensor.yaml, measurement sigmas in pixels scaled by the focal length; the variant picks the error form and the
/// measurements.
FilterConfig filter_config(const plv::drivers::euroc::EurocSequence& seq, const plv::sim::Variant& v);

/// Front-end settings for the variant (lines and VPs only where the variant uses them).
plv::frontend::FrontendConfig frontend_config(const plv::drivers::euroc::EurocSequence& seq,
                                              const plv::sim::Variant& v);

}  // namespace plv::replay
