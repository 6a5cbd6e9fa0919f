#include "plv/drivers/euroc/sensor_yaml.hpp"

#include <exception>

#include "plv/yaml/yaml_file.hpp"

namespace plv::drivers::euroc {
namespace {

using plv::yaml::describe;
using plv::yaml::line_of;

// "<name>:<line>: why", or "<name>: why" without a line (a missing key).
std::string at(std::string_view name, int line, const std::string& why) {
  return std::string(name) + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + why;
}

// The root mapping of a parsed file; an empty document is accepted when `empty_ok`.
bool root_mapping(std::string_view text, std::string_view name, bool empty_ok, YAML::Node* root, std::string* error) {
  if (!plv::yaml::parse_document(text, name, root, error)) return false;
  if (root->IsNull()) {
    if (empty_ok) return true;
    *error = at(name, 0, "no 'key: value' content (empty file?)");
    return false;
  }
  return plv::yaml::check_mapping(*root, "", name, error);
}

bool read_T_BS(const YAML::Node& tbs, std::string_view name, Eigen::Matrix4d* T_B_S, std::string* error) {
  if (!plv::yaml::check_mapping(tbs, "T_BS", name, error)) return false;
  for (const char* rc : {"rows", "cols"}) {
    const YAML::Node v = tbs[rc];
    int n = 0;
    if (v.IsDefined() && (!v.IsScalar() || !plv::yaml::to_int(v.Scalar(), &n) || n != 4)) {
      *error =
          at(name, plv::yaml::line_of_value(tbs, rc), std::string("T_BS.") + rc + ": expected 4, found " + describe(v));
      return false;
    }
  }
  const YAML::Node data = tbs["data"];
  if (!data.IsDefined()) {
    *error = at(name, line_of(tbs), "T_BS: missing key 'data' (16 numbers, row-major)");
    return false;
  }
  if (!data.IsSequence() || data.size() != 16) {
    *error = at(name, plv::yaml::line_of_value(tbs, "data"),
                "T_BS.data: expected 16 numbers, found " +
                    (data.IsSequence() ? "a list of " + std::to_string(data.size()) : describe(data)));
    return false;
  }
  Eigen::Matrix4d T;
  for (std::size_t i = 0; i < 16; ++i) {
    const YAML::Node item = data[i];
    double v = 0.0;
    if (!item.IsScalar() || !plv::yaml::to_finite_double(item.Scalar(), &v)) {
      *error = at(name, line_of(item),
                  "T_BS.data: value " + std::to_string(i + 1) + " is not a finite number (" + describe(item) + ")");
      return false;
    }
    T(static_cast<Eigen::Index>(i / 4), static_cast<Eigen::Index>(i % 4)) = v;
  }
  // 1e-3 on R^T R - I (Frobenius): the files print rotations to 9+ digits; this admits any honest
  // rounding and rejects a matrix that is not a rotation. The last row is exact in every ASL file.
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    *error = at(name, line_of(data), "T_BS is not a rigid transform");
    return false;
  }
  *T_B_S = T;
  return true;
}

bool build_imu(const YAML::Node& root, std::string_view name, ImuCalibration* out, std::string* error) {
  ImuCalibration c;
  const struct {
    const char* key;
    double* dst;
  } scalars[] = {{"gyroscope_noise_density", &c.gyro_noise_density},
                 {"gyroscope_random_walk", &c.gyro_random_walk},
                 {"accelerometer_noise_density", &c.accel_noise_density},
                 {"accelerometer_random_walk", &c.accel_random_walk},
                 {"rate_hz", &c.rate_hz}};
  for (const auto& s : scalars) {
    const YAML::Node v = root[s.key];
    if (!v.IsDefined()) {
      *error = at(name, 0, std::string("missing key '") + s.key + "'");
      return false;
    }
    if (!v.IsScalar() || !plv::yaml::to_finite_double(v.Scalar(), s.dst) || !(*s.dst > 0.0)) {
      *error = at(name, plv::yaml::line_of_value(root, s.key),
                  std::string("'") + s.key + "' must be a positive number, found " + describe(v));
      return false;
    }
  }
  if (const YAML::Node tbs = root["T_BS"]; tbs.IsDefined()) {
    if (tbs.IsNull()) {
      *error = at(name, plv::yaml::line_of_value(root, "T_BS"), "T_BS: missing key 'data' (16 numbers, row-major)");
      return false;
    }
    if (!read_T_BS(tbs, name, &c.T_B_S, error)) return false;
  }
  *out = c;
  return true;
}

}  // namespace

bool parse_imu_yaml(std::string_view text, std::string_view name, ImuCalibration* out, std::string* error) {
  std::string err;
  YAML::Node root;
  bool ok = false;
  try {
    ok = root_mapping(text, name, false, &root, &err) && build_imu(root, name, out, &err);
  } catch (const std::exception& e) {  // yaml-cpp's accessors; not expected after the checks
    err = at(name, 0, std::string("YAML reader failed: ") + e.what());
  }
  if (!ok && error) *error = err;
  return ok;
}

bool load_imu_yaml(const std::string& path, ImuCalibration* out, std::string* error) {
  std::string text, err;
  if (!plv::yaml::read_text_file(path, &text, &err)) {
    if (error) *error = err;
    return false;
  }
  return parse_imu_yaml(text, path, out, error);
}

bool parse_body_yaml(std::string_view text, std::string_view name, BodyInfo* out, std::string* error) {
  std::string err;
  YAML::Node root;
  BodyInfo b;
  bool ok = false;
  try {
    ok = root_mapping(text, name, true, &root, &err);
    if (ok && root.IsMap()) {
      if (const YAML::Node c = root["comment"]; c.IsDefined()) {
        if (c.IsScalar()) {
          b.comment = c.Scalar();
        } else if (!c.IsNull()) {
          err = at(name, plv::yaml::line_of_value(root, "comment"), "'comment' must be text, found " + describe(c));
          ok = false;
        }
      }
    }
  } catch (const std::exception& e) {
    err = at(name, 0, std::string("YAML reader failed: ") + e.what());
    ok = false;
  }
  if (!ok) {
    if (error) *error = err;
    return false;
  }
  *out = b;
  return true;
}

bool load_body_yaml(const std::string& path, BodyInfo* out, std::string* error) {
  std::string text, err;
  if (!plv::yaml::read_text_file(path, &text, &err)) {
    if (error) *error = err;
    return false;
  }
  return parse_body_yaml(text, path, out, error);
}

}  // namespace plv::drivers::euroc
