#include "plv/drivers/euroc/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

#include "plv/frontend/camera_yaml.hpp"
#include "plv/time.hpp"

namespace plv::drivers::euroc {
namespace {

void strip_right(std::string* s) {
  while (!s->empty() && (s->back() == '\r' || s->back() == ' ' || s->back() == '\t')) s->pop_back();
}

bool parse_i64(const std::string& s, std::int64_t* v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/// Strict finite double: the whole field.
bool parse_f64(const std::string& s, double* v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*v);
}

void split_csv(const std::string& line, std::vector<std::string>* f) {
  f->clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    std::string item = line.substr(start, c == std::string::npos ? std::string::npos : c - start);
    const std::size_t first = item.find_first_not_of(" \t");
    item.erase(0, first == std::string::npos ? item.size() : first);
    strip_right(&item);
    f->push_back(std::move(item));
    if (c == std::string::npos) break;
    start = c + 1;
  }
}

/// Calls row(fields, lineno) for every non-empty, non-comment line of the file (CRLF or LF). A row for
/// which it returns a non-empty reason is dropped and logged. False only if the file cannot be opened.
template <typename Row>
bool for_each_row(const std::string& path, ReadLog* log, std::string* error, Row&& row) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (error) *error = path + ": cannot open";
    return false;
  }
  std::string line;
  std::vector<std::string> fields;
  int lineno = 0;
  while (std::getline(f, line)) {
    ++lineno;
    strip_right(&line);
    if (line.empty() || line[0] == '#') continue;
    split_csv(line, &fields);
    const std::string why = row(fields, lineno);
    if (!why.empty() && log) log->drop(path, lineno, why);
  }
  return true;
}

bool nonempty(bool ok, const std::string& path, const char* what, std::string* error) {
  if (!ok && error) *error = path + ": no valid " + what + " rows";
  return ok;
}

std::int64_t median_step(const std::vector<std::int64_t>& t) {
  if (t.size() < 2) return 0;
  std::vector<std::int64_t> d(t.size() - 1);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) d[i] = t[i + 1] - t[i];
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

bool read_image_list(const std::string& cam0_dir, std::vector<ImageEntry>* out, ReadLog* log, std::string* error) {
  out->clear();
  const std::string path = cam0_dir + "/data.csv";
  const bool opened =
      for_each_row(path, log, error, [&](const std::vector<std::string>& fields, int lineno) -> std::string {
        ImageEntry e;
        if (fields.size() != 2 || !parse_i64(fields[0], &e.t_ns) || fields[1].empty()) {
          return "expected 'timestamp,filename'";
        }
        if (fields[1].find('/') != std::string::npos) return "file name with a path separator";
        if (!out->empty() && e.t_ns <= out->back().t_ns) return "timestamp not increasing";
        e.path = cam0_dir + "/data/" + fields[1];
        e.line = lineno;
        out->push_back(e);
        return {};
      });
  if (!opened || !nonempty(!out->empty(), path, "image", error)) return false;
  std::vector<std::int64_t> t(out->size());
  for (std::size_t i = 0; i < out->size(); ++i) t[i] = (*out)[i].t_ns;
  const std::int64_t period = median_step(t);
  for (std::size_t i = 1; log && period > 0 && i < out->size(); ++i) {
    const std::int64_t d = t[i] - t[i - 1];
    if (2 * d > 3 * period) {
      const std::int64_t missing = (d + period / 2) / period - 1;
      log->missing_frames += static_cast<std::uint64_t>(std::max<std::int64_t>(missing, 1));
      log->gap(path, (*out)[i].line,
               "gap of " + std::to_string(d / 1'000'000) + " ms before this frame (about " +
                   std::to_string(std::max<std::int64_t>(missing, 1)) + " missing frames)",
               "camera gap");
    }
  }
  return true;
}

bool read_groundtruth(const std::string& csv_path, std::vector<GroundTruthState>* out, ReadLog* log,
                      std::string* error) {
  out->clear();
  const bool opened =
      for_each_row(csv_path, log, error, [&](const std::vector<std::string>& fields, int) -> std::string {
        GroundTruthState g;
        double v[16] = {};
        if (fields.size() < 8 || !parse_i64(fields[0], &g.t_ns)) return "expected timestamp, p xyz, q wxyz, ...";
        const std::size_t nv = fields.size() >= 17 ? 16 : 7;  // full state, or pose only
        for (std::size_t i = 0; i < nv; ++i) {
          if (!parse_f64(fields[i + 1], &v[i])) return "field " + std::to_string(i + 2) + " is not a finite number";
        }
        const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
        if (std::abs(q.norm() - 1.0) > 0.1) return "quaternion far from unit norm";
        if (!out->empty() && g.t_ns <= out->back().t_ns) return "timestamp not increasing";
        g.p_I_in_G = Eigen::Vector3d(v[0], v[1], v[2]);
        g.q_G_I = q.normalized();
        g.v_I_in_G = Eigen::Vector3d(v[7], v[8], v[9]);
        g.b_g = Eigen::Vector3d(v[10], v[11], v[12]);
        g.b_a = Eigen::Vector3d(v[13], v[14], v[15]);
        out->push_back(g);
        return {};
      });
  return opened && nonempty(!out->empty(), csv_path, "ground-truth", error);
}

bool read_imu(const std::string& csv_path, double rate_hz, std::vector<plv::platform::ImuSample>* out, ReadLog* log,
              std::string* error) {
  out->clear();
  const bool opened =
      for_each_row(csv_path, log, error, [&](const std::vector<std::string>& fields, int lineno) -> std::string {
        plv::platform::ImuSample r;
        if (fields.size() != 7 || !parse_i64(fields[0], &r.t_ns)) return "expected timestamp, w xyz, a xyz";
        for (std::size_t i = 0; i < 3; ++i) {
          if (!parse_f64(fields[i + 1], &r.gyro_rad_s[i]) || !parse_f64(fields[i + 4], &r.accel_m_s2[i])) {
            return "non-numeric or non-finite field";
          }
        }
        if (!out->empty() && r.t_ns <= out->back().t_ns) return "timestamp not increasing (out-of-order row)";
        r.sequence = static_cast<std::uint64_t>(lineno);
        out->push_back(r);
        return {};
      });
  if (!opened || !nonempty(!out->empty(), csv_path, "IMU", error)) return false;
  std::int64_t period = rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(1e9 / rate_hz)) : 0;
  if (period == 0) {
    std::vector<std::int64_t> t(out->size());
    for (std::size_t i = 0; i < out->size(); ++i) t[i] = (*out)[i].t_ns;
    period = median_step(t);
  }
  for (std::size_t i = 1; log && period > 0 && i < out->size(); ++i) {
    const std::int64_t d = (*out)[i].t_ns - (*out)[i - 1].t_ns;
    if (2 * d > 5 * period) {
      log->gap(csv_path, csv_line((*out)[i]), "IMU gap of " + std::to_string(d / 1'000'000) + " ms before this sample",
               "IMU gap");
    }
  }
  return true;
}

plv::eval::Trajectory to_trajectory(const std::vector<GroundTruthState>& gt) {
  plv::eval::Trajectory t(gt.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    t[i].t_ns = gt[i].t_ns;
    t[i].R_W_I = gt[i].q_G_I.toRotationMatrix();
    t[i].p_I_in_W = gt[i].p_I_in_G;
  }
  return t;
}

bool interpolate_state(const std::vector<GroundTruthState>& gt, std::int64_t t_ns, std::int64_t max_gap_ns,
                       GroundTruthState* out) {
  if (gt.empty() || t_ns < gt.front().t_ns || t_ns > gt.back().t_ns) return false;
  const auto it = std::lower_bound(gt.begin(), gt.end(), t_ns,
                                   [](const GroundTruthState& g, std::int64_t t) { return g.t_ns < t; });
  if (it->t_ns == t_ns) {
    *out = *it;
    return true;
  }
  const GroundTruthState& a = *(it - 1);
  const GroundTruthState& b = *it;
  // The pose through plv::eval's interpolation (one definition for the replay and the metrics).
  const plv::eval::Trajectory pair = to_trajectory({a, b});
  plv::eval::StampedPose pose;
  if (!plv::eval::interpolate(pair, t_ns, max_gap_ns, pose)) return false;
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  out->t_ns = t_ns;
  out->p_I_in_G = pose.p_I_in_W;
  out->q_G_I = Eigen::Quaterniond(pose.R_W_I);
  out->v_I_in_G = (1.0 - s) * a.v_I_in_G + s * b.v_I_in_G;
  out->b_g = (1.0 - s) * a.b_g + s * b.b_g;
  out->b_a = (1.0 - s) * a.b_a + s * b.b_a;
  return true;
}

bool integrate_gyro(const std::vector<plv::platform::ImuSample>& imu, std::int64_t t_a, std::int64_t t_b,
                    const Eigen::Vector3d& b_g, Eigen::Matrix3d* R_Ia_Ib) {
  if (imu.size() < 2 || t_b < t_a || t_a < imu.front().t_ns || t_b > imu.back().t_ns) return false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  auto it = std::upper_bound(imu.begin(), imu.end(), t_a,
                             [](std::int64_t t, const plv::platform::ImuSample& r) { return t < r.t_ns; });
  std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - imu.begin() - 1, 0));
  for (; i + 1 < imu.size() && imu[i].t_ns < t_b; ++i) {
    const std::int64_t lo = std::max(t_a, imu[i].t_ns), hi = std::min(t_b, imu[i + 1].t_ns);
    if (hi <= lo) continue;
    const Eigen::Vector3d phi = (Eigen::Vector3d::Map(imu[i].gyro_rad_s.data()) - b_g) * plv::ns_to_s(hi - lo);
    const double a = phi.norm();
    if (a > 1e-15) R = R * Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
  }
  *R_Ia_Ib = R;
  return true;
}

bool EurocSequence::load(const std::string& dir, std::string* error) {
  mav0_dir = dir;
  if (!std::ifstream(mav0_dir + "/cam0/data.csv") && std::ifstream(dir + "/mav0/cam0/data.csv")) {
    mav0_dir = dir + "/mav0";
  }
  log = ReadLog{};
  body = BodyInfo{};
  if (!plv::frontend::load_camera_yaml(mav0_dir + "/cam0/sensor.yaml", &cam, error) ||
      !load_imu_yaml(mav0_dir + "/imu0/sensor.yaml", &imu_calib, error) ||
      !read_image_list(mav0_dir + "/cam0", &images, &log, error) ||
      !read_imu(mav0_dir + "/imu0/data.csv", imu_calib.rate_hz, &imu, &log, error)) {
    return false;
  }
  const std::string body_path = mav0_dir + "/body.yaml";
  if (std::ifstream(body_path) && !load_body_yaml(body_path, &body, error)) return false;
  gt.clear();
  const std::string gt_path = mav0_dir + "/state_groundtruth_estimate0/data.csv";
  if (std::ifstream(gt_path) && !read_groundtruth(gt_path, &gt, &log, error)) return false;
  gt_poses = to_trajectory(gt);
  return true;
}

bool EurocSequence::camera_pose(std::size_t k, Eigen::Matrix3d* R_G_C, Eigen::Vector3d* p_C_in_G) const {
  plv::eval::StampedPose g;
  if (k >= images.size() || !plv::eval::interpolate(gt_poses, images[k].t_ns, kMaxGroundTruthGapNs, g)) return false;
  *R_G_C = g.R_W_I * cam.R_I_C;
  *p_C_in_G = g.p_I_in_W + g.R_W_I * cam.p_C_in_I;
  return true;
}

bool EurocSequence::gyro_prior(std::size_t k, Eigen::Matrix3d* R_cur_prev) const {
  if (k == 0 || k >= images.size()) return false;
  Eigen::Matrix3d R_prev_cur_I;
  GroundTruthState g;
  const Eigen::Vector3d b_g =
      interpolate_state(gt, images[k - 1].t_ns, kMaxGroundTruthGapNs, &g) ? g.b_g : Eigen::Vector3d::Zero();
  if (!integrate_gyro(imu, images[k - 1].t_ns, images[k].t_ns, b_g, &R_prev_cur_I)) return false;
  *R_cur_prev = cam.R_I_C.transpose() * R_prev_cur_I.transpose() * cam.R_I_C;
  return true;
}

}  // namespace plv::drivers::euroc
