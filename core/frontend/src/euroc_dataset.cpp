#include "plv/frontend/euroc_dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

#include "plv/frontend/camera_yaml.hpp"

namespace plv::frontend {
namespace {

void strip_cr(std::string* s) {
  while (!s->empty() && (s->back() == '\r' || s->back() == ' ')) s->pop_back();
}

bool parse_i64(const std::string& s, std::int64_t* v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    std::string item = line.substr(start, c == std::string::npos ? std::string::npos : c - start);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    strip_cr(&item);
    f.push_back(item);
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return f;
}

/// Strict finite double: the whole field.
bool parse_f64(const std::string& s, double* v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*v);
}

/// Calls row(fields) for every non-empty, non-comment line of the CSV file (CRLF or LF). A row that
/// returns false stops the reading with "<path>:<line>: <what>" in *error.
template <typename Row>
bool read_csv_rows(const std::string& path, const char* what, std::string* error, Row&& row) {
  std::ifstream f(path);
  if (!f) {
    if (error) *error = path + ": cannot open";
    return false;
  }
  std::string line;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    strip_cr(&line);
    if (line.empty() || line[0] == '#') continue;
    if (!row(split_csv(line))) {
      if (error) *error = path + ":" + std::to_string(lineno) + ": " + what;
      return false;
    }
  }
  return true;
}

}  // namespace

bool read_image_list(const std::string& cam0_dir, std::vector<ImageEntry>* out, std::string* error) {
  out->clear();
  return read_csv_rows(cam0_dir + "/data.csv", "expected 'timestamp,filename'", error,
                       [&](const std::vector<std::string>& fields) {
                         ImageEntry e;
                         if (fields.size() != 2 || !parse_i64(fields[0], &e.t_ns) || fields[1].empty()) return false;
                         e.path = cam0_dir + "/data/" + fields[1];
                         out->push_back(e);
                         return true;
                       });
}

bool read_groundtruth(const std::string& csv_path, std::vector<GroundTruthPose>* out, std::string* error) {
  out->clear();
  return read_csv_rows(csv_path, "malformed ground-truth line", error, [&](const std::vector<std::string>& fields) {
    GroundTruthPose g;
    double v[13] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    bool ok = fields.size() >= 8 && parse_i64(fields[0], &g.t_ns);
    const int nv = fields.size() >= 14 ? 13 : 7;  // with velocity and gyro bias, or pose only
    for (int i = 0; ok && i < nv; ++i) ok = parse_f64(fields[static_cast<std::size_t>(i) + 1], &v[i]);
    if (!ok) return false;
    g.p_I_in_G = Eigen::Vector3d(v[0], v[1], v[2]);
    g.q_G_I = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized();
    g.b_g = Eigen::Vector3d(v[10], v[11], v[12]);
    out->push_back(g);
    return true;
  });
}

bool read_gyro(const std::string& csv_path, std::vector<GyroSample>* out, std::string* error) {
  out->clear();
  return read_csv_rows(csv_path, "malformed IMU line", error, [&](const std::vector<std::string>& fields) {
    GyroSample g;
    bool ok = fields.size() >= 4 && parse_i64(fields[0], &g.t_ns);
    for (int i = 0; ok && i < 3; ++i) ok = parse_f64(fields[static_cast<std::size_t>(i) + 1], &g.w[i]);
    if (!ok) return false;
    out->push_back(g);
    return true;
  });
}

bool integrate_gyro(const std::vector<GyroSample>& imu, std::int64_t t_a, std::int64_t t_b, const Eigen::Vector3d& b_g,
                    Eigen::Matrix3d* R_Ia_Ib) {
  if (imu.size() < 2 || t_b < t_a || t_a < imu.front().t_ns || t_b > imu.back().t_ns) return false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (std::size_t i = 0; i + 1 < imu.size(); ++i) {
    const std::int64_t lo = std::max(t_a, imu[i].t_ns), hi = std::min(t_b, imu[i + 1].t_ns);
    if (hi <= lo) continue;
    const Eigen::Vector3d phi = (imu[i].w - b_g) * (static_cast<double>(hi - lo) * 1e-9);
    const double a = phi.norm();
    if (a > 1e-15) R = R * Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
  }
  *R_Ia_Ib = R;
  return true;
}

bool interpolate_pose(const std::vector<GroundTruthPose>& gt, std::int64_t t_ns, GroundTruthPose* out) {
  if (gt.empty() || t_ns < gt.front().t_ns || t_ns > gt.back().t_ns) return false;
  const auto it =
      std::lower_bound(gt.begin(), gt.end(), t_ns, [](const GroundTruthPose& g, std::int64_t t) { return g.t_ns < t; });
  if (it->t_ns == t_ns) {
    *out = *it;
    return true;
  }
  const GroundTruthPose& b = *it;
  const GroundTruthPose& a = *(it - 1);
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  out->t_ns = t_ns;
  out->p_I_in_G = (1.0 - s) * a.p_I_in_G + s * b.p_I_in_G;
  out->q_G_I = a.q_G_I.slerp(s, b.q_G_I);
  out->b_g = (1.0 - s) * a.b_g + s * b.b_g;
  return true;
}

bool EurocSequence::load(const std::string& mav0_dir, std::string* error) {
  return load_camera_yaml(mav0_dir + "/cam0/sensor.yaml", &cam, error) &&
         read_image_list(mav0_dir + "/cam0", &images, error) &&
         read_groundtruth(mav0_dir + "/state_groundtruth_estimate0/data.csv", &gt, error) &&
         read_gyro(mav0_dir + "/imu0/data.csv", &gyro, error);
}

bool EurocSequence::camera_pose(std::size_t k, Eigen::Matrix3d* R_G_C, Eigen::Vector3d* p_C_in_G) const {
  GroundTruthPose g;
  if (k >= images.size() || !interpolate_pose(gt, images[k].t_ns, &g)) return false;
  const Eigen::Matrix3d R_G_I = g.q_G_I.toRotationMatrix();
  *R_G_C = R_G_I * cam.R_I_C;
  *p_C_in_G = g.p_I_in_G + R_G_I * cam.p_C_in_I;
  return true;
}

bool EurocSequence::gyro_prior(std::size_t k, Eigen::Matrix3d* R_cur_prev) const {
  if (k == 0 || k >= images.size()) return false;
  Eigen::Matrix3d R_prev_cur_I;
  GroundTruthPose g;
  const Eigen::Vector3d b_g = interpolate_pose(gt, images[k - 1].t_ns, &g) ? g.b_g : Eigen::Vector3d::Zero();
  if (!integrate_gyro(gyro, images[k - 1].t_ns, images[k].t_ns, b_g, &R_prev_cur_I)) return false;
  *R_cur_prev = cam.R_I_C.transpose() * R_prev_cur_I.transpose() * cam.R_I_C;
  return true;
}

}  // namespace plv::frontend
