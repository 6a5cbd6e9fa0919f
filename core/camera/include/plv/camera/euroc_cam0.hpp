#pragma once
// EuRoC's cam0 as the project's one camera model (plv::CameraModel, plv/camera/camera_model.hpp:
// pinhole with radial-tangential distortion and T_I_C): the renderer's camera (core/render, which uses
// the model's renderer-side evaluation, normalised_from_pixel_newton) and the tests' reference camera.
#include "plv/camera/camera_model.hpp"

namespace plv {

/// EuRoC MAV cam0: the resolution, intrinsics, distortion and T_BS of mav0/cam0/sensor.yaml (facts of
/// the dataset; its frame rate, 20 Hz, is render::SequenceConfig::camera_rate_hz). The printed rotation
/// is replaced by its nearest rotation, as the front end's sensor.yaml reader does.
CameraModel euroc_cam0();

}  // namespace plv
