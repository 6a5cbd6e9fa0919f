#include "plv/frontend/kalibr_camchain.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <exception>
#include <string>

#include "plv/yaml/yaml_file.hpp"

namespace plv::frontend {
namespace {

using plv::yaml::describe;
using plv::yaml::line_of;
using plv::yaml::line_of_value;

/// A failure with its line (0: none, printed "EOF").
struct Failure {
  int line = 0;
  std::string reason;
};

/// n finite numbers from a YAML list node; `path` names it in messages.
bool numbers(const YAML::Node& v, int key_line, const std::string& path, std::size_t n, double* out, Failure* fail) {
  return plv::yaml::finite_numbers(v, key_line, path, n, out, &fail->line, &fail->reason);
}

bool scalar(const YAML::Node& map, const std::string& key, const std::string& path, std::string* out, Failure* fail) {
  const YAML::Node v = map[key];
  if (!v.IsDefined()) {
    *fail = {0, "missing key '" + path + "'"};
    return false;
  }
  if (!v.IsScalar()) {
    *fail = {line_of_value(map, key), "'" + path + "' must be a single value, found " + describe(v)};
    return false;
  }
  *out = v.Scalar();
  return true;
}

bool read_T_cam_imu(const YAML::Node& cam, const std::string& prefix, CameraModel* m, Failure* fail) {
  const std::string path = prefix + "T_cam_imu";
  const YAML::Node t = cam["T_cam_imu"];
  if (!t.IsDefined()) {
    *fail = {0, "missing key '" + path + "' (a camchain without the IMU: run Kalibr's camera-IMU calibration)"};
    return false;
  }
  const int line = line_of_value(cam, "T_cam_imu");
  if (!t.IsSequence() || t.size() != 4) {
    *fail = {line, "'" + path + "' must be 4 rows of 4 numbers, found " + describe(t)};
    return false;
  }
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    double row[4];
    if (!numbers(t[static_cast<std::size_t>(r)], line_of(t[static_cast<std::size_t>(r)]),
                 path + " row " + std::to_string(r + 1), 4, row, fail)) {
      return false;
    }
    for (int c = 0; c < 4; ++c) T(r, c) = row[c];
  }
  // The same bounds as the EuRoC reader's T_BS (camera_yaml.cpp): print rounding only.
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    *fail = {line, "'" + path + "' last row must be [0, 0, 0, 1]"};
    return false;
  }
  const Eigen::Matrix3d R_C_I = T.topLeftCorner<3, 3>();
  if ((R_C_I.transpose() * R_C_I - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 ||
      R_C_I.determinant() <= 0.0) {
    *fail = {line, "'" + path + "' rotation is not a rotation (orthonormal within 1e-4, det +1)"};
    return false;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R_C_I, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  const Eigen::Vector3d p_I_in_C = T.topRightCorner<3, 1>();
  m->R_I_C = R.transpose();
  m->p_C_in_I = -(R.transpose() * p_I_in_C);
  return true;
}

bool build(const YAML::Node& root, std::string_view name, const std::string& camera, CameraModel* m, Failure* fail) {
  std::string err;
  if (!root.IsMap()) {
    *fail = {0, "a camchain must be a mapping of cameras (cam0: ...), found " + describe(root)};
    return false;
  }
  if (!plv::yaml::check_mapping(root, "", name, &err)) {
    *fail = {-1, err};
    return false;
  }
  const YAML::Node cam = root[camera];
  if (!cam.IsDefined()) {
    *fail = {0, "no camera '" + camera + "' in the camchain"};
    return false;
  }
  if (!cam.IsMap()) {
    *fail = {line_of_value(root, camera), "'" + camera + "' must be a mapping, found " + describe(cam)};
    return false;
  }
  if (!plv::yaml::check_mapping(cam, camera, name, &err)) {
    *fail = {-1, err};
    return false;
  }
  const std::string pre = camera + ".";
  std::string model;
  if (!scalar(cam, "camera_model", pre + "camera_model", &model, fail)) return false;
  if (model != "pinhole") {
    *fail = {line_of_value(cam, "camera_model"), "camera_model '" + model + "' is not supported (only pinhole)"};
    return false;
  }
  double k[4];
  if (!numbers(cam["intrinsics"], line_of_value(cam, "intrinsics"), pre + "intrinsics", 4, k, fail)) return false;
  if (!(k[0] > 0.0 && k[1] > 0.0)) {
    *fail = {line_of_value(cam, "intrinsics"), "focal lengths fu, fv must be positive"};
    return false;
  }
  const YAML::Node res = cam["resolution"];
  double wh[2];
  if (!numbers(res, line_of_value(cam, "resolution"), pre + "resolution", 2, wh, fail)) return false;
  if (wh[0] != std::floor(wh[0]) || wh[1] != std::floor(wh[1]) || wh[0] < 1 || wh[1] < 1 || wh[0] > 65536 ||
      wh[1] > 65536) {
    *fail = {line_of_value(cam, "resolution"), "'" + pre + "resolution' must be two integers in 1..65536"};
    return false;
  }
  std::string dm;
  if (!scalar(cam, "distortion_model", pre + "distortion_model", &dm, fail)) return false;
  CameraModel out;
  double d[4] = {0, 0, 0, 0};
  if (dm == "radtan" || dm == "radial-tangential") {
    out.distortion = Distortion::kRadialTangential;
  } else if (dm == "equidistant") {
    out.distortion = Distortion::kEquidistant;
  } else if (dm == "none") {
    out.distortion = Distortion::kRadialTangential;
  } else {
    *fail = {line_of_value(cam, "distortion_model"),
             "distortion_model '" + dm + "' is not supported (radtan, equidistant or none)"};
    return false;
  }
  if (dm != "none" || cam["distortion_coeffs"].IsDefined()) {
    if (!numbers(cam["distortion_coeffs"], line_of_value(cam, "distortion_coeffs"), pre + "distortion_coeffs", 4, d,
                 fail)) {
      return false;
    }
    if (dm == "none" && (d[0] != 0 || d[1] != 0 || d[2] != 0 || d[3] != 0)) {
      *fail = {line_of_value(cam, "distortion_coeffs"), "distortion_model 'none' with non-zero distortion_coeffs"};
      return false;
    }
  }
  const YAML::Node ts = cam["timeshift_cam_imu"];
  if (ts.IsDefined()) {
    double shift = 0;
    if (!ts.IsScalar() || !plv::yaml::to_finite_double(ts.Scalar(), &shift)) {
      *fail = {line_of_value(cam, "timeshift_cam_imu"),
               "'" + pre + "timeshift_cam_imu' must be a finite number [s], found " + describe(ts)};
      return false;
    }
    if (std::abs(shift) > kMaxTimeshiftS) {
      *fail = {line_of_value(cam, "timeshift_cam_imu"),
               "timeshift_cam_imu " + std::to_string(shift) +
                   " s is over the 0.001 s PLV accepts: PLV takes camera and IMU stamps as synchronised; "
                   "correct the camera stamps by it (t_imu = t_cam + shift) and set it to 0"};
      return false;
    }
  }
  out.width = static_cast<int>(wh[0]);
  out.height = static_cast<int>(wh[1]);
  out.fx = k[0];
  out.fy = k[1];
  out.cx = k[2];
  out.cy = k[3];
  for (int i = 0; i < 4; ++i) out.coeffs[static_cast<std::size_t>(i)] = d[i];
  if (!read_T_cam_imu(cam, pre, &out, fail)) return false;
  *m = out;
  return true;
}

}  // namespace

bool looks_like_kalibr_camchain(std::string_view text) {
  YAML::Node root;
  std::string err;
  if (!plv::yaml::parse_document(text, "camchain", &root, &err)) return false;
  try {
    return root.IsMap() && root["cam0"].IsDefined();
  } catch (const std::exception&) {
    return false;
  }
}

bool parse_kalibr_camchain(std::string_view text, std::string_view name, const std::string& camera, CameraModel* out,
                           std::string* error) {
  std::string err;
  YAML::Node root;
  if (!plv::yaml::parse_document(text, name, &root, &err)) {
    if (error) *error = err;
    return false;
  }
  Failure fail;
  bool ok = false;
  try {
    ok = build(root, name, camera, out, &fail);
  } catch (const std::exception& e) {  // yaml-cpp's accessors; not expected after the checks above
    fail = {0, std::string("YAML reader failed: ") + e.what()};
  }
  if (!ok && error) {
    *error = fail.line < 0 ? fail.reason
                           : std::string(name) + ":" +
                                 (fail.line > 0 ? std::to_string(fail.line) : std::string("EOF")) + ": " + fail.reason;
  }
  return ok;
}

}  // namespace plv::frontend
