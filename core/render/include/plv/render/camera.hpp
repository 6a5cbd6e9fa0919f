#pragma once
// The rendered camera: EuRoC's cam0 as the project's one camera model (plv::CameraModel,
// plv/camera/camera_model.hpp: pinhole with radial-tangential distortion and T_I_C). The renderer uses
// the model's renderer-side evaluation (normalised_from_pixel_newton, with its Jacobian).
#include "plv/camera/camera_model.hpp"

namespace plv::render {

/// EuRoC MAV cam0: the resolution, intrinsics, distortion and T_BS of mav0/cam0/sensor.yaml (facts of
/// the dataset; its frame rate, 20 Hz, is SequenceConfig::camera_rate_hz).
CameraModel euroc_cam0();

}  // namespace plv::render
