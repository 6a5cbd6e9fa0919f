#include "plv/app/calibration_loader.hpp"

#include "plv/app/euroc_vio.hpp"
#include "plv/frontend/camera_yaml.hpp"

namespace plv::replay {

std::string short_source(const std::string& path) {
  const std::size_t last = path.find_last_of('/');
  if (last == std::string::npos || last == 0) return path;
  const std::size_t prev = path.find_last_of('/', last - 1);
  return prev == std::string::npos ? path : path.substr(prev + 1);
}

plv::health::CalibrationInput calibration_input(const plv::CameraModel& cam,
                                                const plv::drivers::euroc::ImuCalibration& imu, const char* source) {
  plv::health::CalibrationInput c;
  c.width = cam.width;
  c.height = cam.height;
  c.fx = cam.fx;
  c.fy = cam.fy;
  c.cx = cam.cx;
  c.cy = cam.cy;
  c.distortion = cam.distortion == plv::Distortion::kEquidistant ? plv::health::DistortionModel::kEquidistant
                                                                 : plv::health::DistortionModel::kRadialTangential;
  c.coeffs = cam.coeffs;
  c.R_I_C = cam.R_I_C;
  c.p_C_in_I = cam.p_C_in_I;
  c.has_imu_T_BS = true;
  c.imu_T_BS = imu.T_B_S;
  c.imu_T_BS_applied = false;
  c.source = source;
  return c;
}

bool check_loaded_calibration(const plv::CameraModel& cam, const plv::drivers::euroc::ImuCalibration& imu,
                              const std::string& source, plv::health::Registry& reg) {
  const plv::health::CalibrationInput in = calibration_input(cam, imu, source.c_str());
  return plv::health::check_calibration(in, plv::health::CalibrationCheckConfig{}, reg);
}

bool load_calibration(const std::string& cam_yaml, const std::string& imu_yaml, plv::vio::Calibration* calib,
                      plv::health::Registry& reg, std::string* error) {
  plv::CameraModel cam;
  plv::drivers::euroc::ImuCalibration imu;
  if (!plv::frontend::load_camera_yaml(cam_yaml, &cam, error) ||
      !plv::drivers::euroc::load_imu_yaml(imu_yaml, &imu, error)) {
    return false;
  }
  if (!check_loaded_calibration(cam, imu, short_source(cam_yaml) + ", " + short_source(imu_yaml), reg)) {
    *error = "the calibration (" + cam_yaml + ", " + imu_yaml + ") was refused: see the refusals above";
    return false;
  }
  *calib = calibration_of(cam, imu);
  return true;
}

}  // namespace plv::replay
