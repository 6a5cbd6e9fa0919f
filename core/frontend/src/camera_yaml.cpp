#include "plv/frontend/camera_yaml.hpp"

#include <Eigen/Dense>
#include <string>

#include "plv/frontend/kalibr_camchain.hpp"
#include "plv/yaml/yaml_file.hpp"

namespace plv::frontend {
namespace {

using plv::yaml::describe;
using plv::yaml::line_of;
using plv::yaml::line_of_value;

struct Failure {
  int line = 0;  ///< 1-based; 0: no line (a missing key), printed as "EOF"
  std::string reason;
};

class Reader {
 public:
  explicit Reader(const YAML::Node& map) : map_(map) {}

  YAML::Node get(const std::string& key) const { return map_[key]; }
  int line(const std::string& key) const { return line_of_value(map_, key); }

  // A list of exactly n finite numbers; `path` names the key in messages ("intrinsics", "T_BS.data").
  // A list of exactly n finite numbers; `path` names the key in messages ("intrinsics", "T_BS.data").
  bool numbers(const std::string& key, const std::string& path, std::size_t n, double* out, Failure* fail) const {
    return plv::yaml::finite_numbers(map_[key], line_of_value(map_, key), path, n, out, &fail->line, &fail->reason);
  }

  bool scalar(const std::string& key, std::string* out, Failure* fail) const {
    const YAML::Node v = map_[key];
    if (!v.IsDefined()) {
      *fail = {0, "missing key '" + key + "'"};
      return false;
    }
    if (!v.IsScalar()) {
      *fail = {line_of_value(map_, key), "'" + key + "' must be a single value, found " + describe(v)};
      return false;
    }
    *out = v.Scalar();
    return true;
  }

 private:
  const YAML::Node& map_;
};

bool read_resolution(const Reader& rd, CameraModel* cam, Failure* fail) {
  const YAML::Node e = rd.get("resolution");
  if (!e.IsDefined()) {
    *fail = {0, "missing key 'resolution'"};
    return false;
  }
  if (!e.IsSequence() || e.size() != 2) {
    *fail = {rd.line("resolution"), "'resolution' must be [width, height], found " + describe(e)};
    return false;
  }
  const YAML::Node w = e[0], h = e[1];
  if (!w.IsScalar() || !h.IsScalar() || !plv::yaml::to_int(w.Scalar(), &cam->width) ||
      !plv::yaml::to_int(h.Scalar(), &cam->height) || cam->width <= 0 || cam->height <= 0 || cam->width > 65536 ||
      cam->height > 65536) {
    *fail = {line_of(e), "'resolution' must be two positive integers (at most 65536), found [" + describe(w) + ", " +
                             describe(h) + "]"};
    return false;
  }
  return true;
}

bool read_T_BS(const Reader& rd, std::string_view name, CameraModel* cam, Failure* fail) {
  const YAML::Node tbs = rd.get("T_BS");
  if (!tbs.IsDefined() || tbs.IsNull() || (tbs.IsMap() && !tbs["data"].IsDefined())) {
    *fail = {rd.line("T_BS"), "missing key 'T_BS' with 'data'"};
    return false;
  }
  std::string err;
  if (!plv::yaml::check_mapping(tbs, "T_BS", name, &err)) {
    *fail = {-1, err};
    return false;
  }
  const Reader t_rd(tbs);
  for (const char* rc : {"rows", "cols"}) {
    const YAML::Node v = tbs[rc];
    if (!v.IsDefined()) continue;
    int n = 0;
    if (!v.IsScalar() || !plv::yaml::to_int(v.Scalar(), &n) || n != 4) {
      *fail = {line_of_value(tbs, rc), std::string("'T_BS.") + rc + "' must be 4, found " + describe(v)};
      return false;
    }
  }
  double t[16];
  if (!t_rd.numbers("data", "T_BS.data", 16, t, fail)) return false;
  const int line = line_of(tbs["data"]);
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = t[4 * r + c];
  // Thresholds: the file stores its numbers to 1e-12 (EuRoC) or better; 1e-9 on the constant last row
  // admits only print rounding, 1e-4 on R^T R - I admits a rotation printed to 5+ digits.
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    *fail = {line, "'T_BS' last row must be [0, 0, 0, 1]"};
    return false;
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || R.determinant() <= 0.0) {
    *fail = {line, "'T_BS' rotation is not a rotation (orthonormal within 1e-4, det +1)"};
    return false;
  }
  // Project onto SO(3) so that downstream code sees an exact rotation.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  cam->R_I_C = svd.matrixU() * svd.matrixV().transpose();
  cam->p_C_in_I = T.topRightCorner<3, 1>();
  return true;
}

bool build(const YAML::Node& root, std::string_view name, CameraModel* cam, Failure* fail) {
  if (root.IsNull()) {
    *fail = {0, "no 'key: value' content (empty file?)"};
    return false;
  }
  std::string err;
  if (!plv::yaml::check_mapping(root, "", name, &err)) {
    *fail = {-1, err};
    return false;
  }
  const Reader rd(root);
  if (!read_resolution(rd, cam, fail)) return false;
  // camera_model (optional; only pinhole)
  if (rd.get("camera_model").IsDefined()) {
    std::string model;
    if (!rd.scalar("camera_model", &model, fail)) return false;
    if (model != "pinhole") {
      *fail = {rd.line("camera_model"), "camera_model '" + model + "' is not supported (only pinhole)"};
      return false;
    }
  }
  double k[4];
  if (!rd.numbers("intrinsics", "intrinsics", 4, k, fail)) return false;
  if (!(k[0] > 0.0 && k[1] > 0.0)) {
    *fail = {rd.line("intrinsics"), "focal lengths fu, fv must be positive"};
    return false;
  }
  cam->fx = k[0];
  cam->fy = k[1];
  cam->cx = k[2];
  cam->cy = k[3];
  std::string dm;
  if (!rd.scalar("distortion_model", &dm, fail)) return false;
  if (dm == "radial-tangential" || dm == "radtan") {
    cam->distortion = Distortion::kRadialTangential;
  } else if (dm == "equidistant") {
    cam->distortion = Distortion::kEquidistant;
  } else {
    *fail = {rd.line("distortion_model"),
             "distortion_model '" + dm + "' is not supported (radial-tangential or equidistant)"};
    return false;
  }
  double d[4];
  if (!rd.numbers("distortion_coefficients", "distortion_coefficients", 4, d, fail)) return false;
  for (int i = 0; i < 4; ++i) cam->coeffs[i] = d[i];
  return read_T_BS(rd, name, cam, fail);
}

}  // namespace

bool parse_camera_yaml(std::string_view text, std::string_view name, CameraModel* out, std::string* error) {
  std::string err;
  YAML::Node root;
  if (!plv::yaml::parse_document(text, name, &root, &err)) {
    if (error) *error = err;
    return false;
  }
  // Kalibr's camchain-imucam.yaml (a mapping of cameras cam0, cam1, ...): its camera cam0.
  try {
    if (root.IsMap() && root["cam0"].IsDefined()) return parse_kalibr_camchain(text, name, "cam0", out, error);
  } catch (const std::exception&) {
    // not a camchain: read as a sensor.yaml below, which reports what is wrong
  }
  Failure fail;
  CameraModel cam;
  bool ok = false;
  try {
    ok = build(root, name, &cam, &fail);
  } catch (const std::exception& e) {  // yaml-cpp's accessors; not expected after the checks above
    fail = {0, std::string("YAML reader failed: ") + e.what()};
  }
  if (!ok) {
    if (error) {
      // line -1: the reason is a complete "name:line: ..." message already.
      *error = fail.line < 0
                   ? fail.reason
                   : std::string(name) + ":" + (fail.line > 0 ? std::to_string(fail.line) : std::string("EOF")) + ": " +
                         fail.reason;
    }
    return false;
  }
  *out = cam;
  return true;
}

bool load_camera_yaml(const std::string& path, CameraModel* out, std::string* error) {
  std::string text, err;
  if (!plv::yaml::read_text_file(path, &text, &err)) {
    if (error) *error = err;
    return false;
  }
  return parse_camera_yaml(text, path, out, error);
}

}  // namespace plv::frontend
