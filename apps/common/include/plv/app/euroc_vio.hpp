#pragma once
// What the VIO engine (core/vio) takes, from an ASL folder read by drivers/euroc: the calibration
// (cam0/sensor.yaml, imu0/sensor.yaml) and, for a ground-truth start, the ground truth as a callback.
// core/vio never sees an EurocSequence; this is the one place that converts it.
#include <cstddef>
#include <string>

#include "plv/drivers/euroc/dataset.hpp"
#include "plv/vio/calibration.hpp"
#include "plv/vio/engine.hpp"

namespace plv::replay {

/// The sequence's camera model (with T_I_C) and IMU noise and rate.
plv::vio::Calibration calibration_of(const plv::drivers::euroc::EurocSequence& seq);

/// The same from the two calibration parts the readers fill (plv_live reads them from its own files).
plv::vio::Calibration calibration_of(const plv::CameraModel& cam, const plv::drivers::euroc::ImuCalibration& imu);

/// The ground truth of seq (which must outlive the engine) for InitMethod::kGroundTruth: the state
/// interpolated at a frame (kMaxGroundTruthGapNs), and the front end's gyro bias, the ground-truth b_g at
/// the first image inside the ground truth (zero if none is).
plv::vio::GroundTruth ground_truth_of(const plv::drivers::euroc::EurocSequence& seq);

/// Engine options for a replay of seq: variant, start method, records for max_frames frames, and the
/// sequence's ground truth when init is kGroundTruth.
plv::vio::EngineOptions engine_options(const plv::drivers::euroc::EurocSequence& seq, const std::string& variant,
                                       plv::vio::InitMethod init, std::size_t max_frames);

}  // namespace plv::replay
