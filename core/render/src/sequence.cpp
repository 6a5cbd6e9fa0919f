#include "plv/render/sequence.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <initializer_list>
#include <mutex>
#include <thread>

#include <Eigen/Geometry>

#include "plv/render/png.hpp"
#include "plv/render/render_args.hpp"
#include "plv/render/renderer.hpp"
#include "plv/render/scene.hpp"
#include "plv/sim/rng.hpp"

namespace plv::render {
namespace fs = std::filesystem;
namespace {

// Shortest decimal that reads back as the same double.
void put(std::string* s, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x + 0.0);  // + 0.0: no "-0" at rest
  s->append(buf, r.ptr);
}
void put(std::string* s, TimeNs t) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, t);
  s->append(buf, r.ptr);
}

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

bool write_text(const fs::path& path, const std::string& text, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    *error = "cannot create " + path.string();
    return false;
  }
  const std::size_t n = std::fwrite(text.data(), 1, text.size(), f);
  const bool closed = std::fclose(f) == 0;
  if (n != text.size() || !closed) {
    *error = "cannot write " + path.string();
    return false;
  }
  return true;
}

/// A YAML flow list "[a, b, ...]" of shortest round-trip decimals.
void put_list(std::string* s, std::initializer_list<double> xs) {
  *s += '[';
  const char* sep = "";
  for (const double x : xs) {
    *s += sep;
    put(s, x);
    sep = ", ";
  }
  *s += ']';
}

/// The sensor.yaml T_BS block (4x4, row major, rows aligned under the first) of the transform (R, p).
void put_t_bs(std::string* s, const Mat3& R, const Vec3& p) {
  *s += "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 4; ++k) {
      put(s, r == 3 ? (k == 3 ? 1.0 : 0.0) : (k < 3 ? R(r, k) : p[r]));
      if (k < 3) *s += ", ";
    }
    *s += r < 3 ? ",\n         " : "]\n";
  }
}

std::string camera_yaml(const CameraModel& c, double rate_hz) {
  std::string s = "%YAML:1.0\n# General sensor definitions.\nsensor_type: camera\n";
  s += "comment: PLV rendered cam0 (EuRoC VI-Sensor cam0 model, MT9M034)\n\n";
  s += "# Sensor extrinsics wrt. the body-frame.\n";
  put_t_bs(&s, c.R_I_C, c.p_C_in_I);
  s += "\n# Camera specific definitions.\nrate_hz: ";
  put(&s, rate_hz);
  s += "\nresolution: [" + std::to_string(c.width) + ", " + std::to_string(c.height) + "]\n";
  s += "camera_model: pinhole\nintrinsics: ";
  put_list(&s, {c.fx, c.fy, c.cx, c.cy});
  s += " #fu, fv, cu, cv\ndistortion_model: radial-tangential\ndistortion_coefficients: ";
  put_list(&s, {c.coeffs[0], c.coeffs[1], c.coeffs[2], c.coeffs[3]});  // k1 k2 p1 p2
  s += "\n\n";
  return s;
}

/// T_BS = identity: the IMU and the ground truth are the body frame.
void put_identity_t_bs(std::string* s) { put_t_bs(s, Mat3::Identity(), Vec3::Zero()); }

std::string imu_yaml(const SequenceConfig& c) {
  std::string s = "%YAML:1.0\n#Default imu sensor yaml file\nsensor_type: imu\n";
  s += "comment: PLV rendered IMU (EuRoC VI-Sensor IMU model, ADIS16448)\n\n";
  s += "# Sensor extrinsics wrt. the body-frame.\n";
  put_identity_t_bs(&s);
  s += "rate_hz: ";
  put(&s, c.imu_rate_hz);
  s += "\n\n# inertial sensor noise model parameters (static)\n";
  s += "gyroscope_noise_density: ";
  put(&s, c.imu_noise.gyro_noise_density);
  s += "     # [ rad / s / sqrt(Hz) ]   ( gyro \"white noise\" )\ngyroscope_random_walk: ";
  put(&s, c.imu_noise.gyro_random_walk);
  s += "       # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )\naccelerometer_noise_density: ";
  put(&s, c.imu_noise.accel_noise_density);
  s += "  # [ m / s^2 / sqrt(Hz) ]   ( accel \"white noise\" )\naccelerometer_random_walk: ";
  put(&s, c.imu_noise.accel_random_walk);
  s += "    # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )\n\n";
  return s;
}

std::string groundtruth_yaml() {
  std::string s = "# General sensor definitions.\nsensor_type: visual-inertial\n";
  s += "comment: Exact ground truth of the PLV rendered sequence (the simulated IMU's true state).\n\n";
  s += "# Sensor extrinsics wrt. the body-frame.\n";
  put_identity_t_bs(&s);
  return s;
}

}  // namespace

int frame_count(double seconds, double rate_hz) {
  const double n = std::floor(seconds * rate_hz + 0.5);
  return n < 1.0 ? 1 : static_cast<int>(n);
}

void camera_pose(const CameraModel& cam, const sim::TrajectoryState& s, Mat3* R_G_C, Vec3* p_C_in_G) {
  *R_G_C = s.R_G_I * cam.R_I_C;
  *p_C_in_G = s.p_I_in_G + s.R_G_I * cam.p_C_in_I;
}

bool validate(const SequenceConfig& c, std::string* error) {
  const auto bad = [error](const std::string& m) {
    *error = m;
    return false;
  };
  if (!std::isfinite(c.seconds) || c.seconds <= 0.0 || c.seconds > kMaxRenderSeconds)
    return bad("seconds must be in (0, 3600], got " + std::to_string(c.seconds));
  if (!std::isfinite(c.camera_rate_hz) || c.camera_rate_hz <= 0.0)
    return bad("camera rate must be positive, got " + std::to_string(c.camera_rate_hz));
  if (!std::isfinite(c.imu_rate_hz) || c.imu_rate_hz <= 0.0)
    return bad("IMU rate must be positive, got " + std::to_string(c.imu_rate_hz));
  const double ratio = c.imu_rate_hz / c.camera_rate_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0)
    return bad("IMU rate must be a whole multiple of the camera rate, got " + std::to_string(ratio));
  const double dt_ns = 1e9 / c.imu_rate_hz;
  if (std::abs(dt_ns - std::round(dt_ns)) > 1e-6) return bad("IMU period must be a whole number of nanoseconds");
  if (c.t0_ns < 0) return bad("t0_ns must not be negative");
  const RoomTrajectoryConfig& tr = c.trajectory;
  if (!std::isfinite(tr.rest_s) || !(tr.rest_s >= 0.0) || tr.rest_s > kMaxRenderSeconds)
    return bad("rest must be in [0, 3600] s, got " + std::to_string(tr.rest_s));
  if (!std::isfinite(tr.ramp_s) || !(tr.ramp_s >= 0.0) || tr.ramp_s > kMaxRenderSeconds ||
      (tr.ramp_s > 0.0 && tr.ramp_s < kMinRampSeconds))
    return bad("ramp must be 0 or in [0.05, 3600] s, got " + std::to_string(tr.ramp_s));
  if (tr.ramp_s == 0.0 && tr.rest_s != 0.0) return bad("a ramp of 0 s (start in full motion) needs a rest of 0 s");
  if (tr.shape != TrajectoryShape::kSines && tr.shape != TrajectoryShape::kOrbit)
    return bad("unknown trajectory shape");
  if (c.threads < 0 || c.threads > kMaxRenderThreads)
    return bad("threads must be in 0..256, got " + std::to_string(c.threads));
  if (!(c.pixel_noise_sigma >= 0.0F) || c.pixel_noise_sigma > 50.0F) return bad("pixel noise sigma must be in [0, 50]");
  return true;
}

bool make_sequence_data(const SequenceConfig& c, SequenceData* out, std::string* error) {
  if (!validate(c, error)) return false;
  const int frames = frame_count(c.seconds, c.camera_rate_hz);
  out->imu_per_frame = static_cast<int>(std::lround(c.imu_rate_hz / c.camera_rate_hz));
  const int n_imu = frames * out->imu_per_frame + 1;  // up to one frame period after the last frame

  sim::ImuSimConfig ic;
  ic.rate_hz = c.imu_rate_hz;
  ic.noise = c.imu_noise;
  ic.white_noise = c.imu_white_noise;
  ic.bias_walk = c.imu_bias_walk;
  sim::Rng bias0(c.seed, 0, sim::Stream::kInitialError);
  for (int a = 0; a < 3; ++a) ic.b_g0[a] = bias0.uniform(-c.gyro_bias0_max, c.gyro_bias0_max);
  for (int a = 0; a < 3; ++a) ic.b_a0[a] = bias0.uniform(-c.accel_bias0_max, c.accel_bias0_max);
  sim::Rng noise(c.seed, 0, sim::Stream::kImuNoise);
  sim::Rng walk(c.seed, 0, sim::Stream::kImuBiasWalk);
  const RoomTrajectory traj(c.seed, c.trajectory);
  out->imu = sim::simulate_imu([&traj](double t) { return traj.at(t); }, ic, c.t0_ns, n_imu, noise, walk, &out->bias);
  const TimeNs dt = ic.dt_ns();
  out->truth.resize(static_cast<std::size_t>(n_imu));
  for (int k = 0; k < n_imu; ++k) out->truth[static_cast<std::size_t>(k)] = traj.at(ns_to_s(dt * k));
  out->frame_t_ns.resize(static_cast<std::size_t>(frames));
  for (int k = 0; k < frames; ++k)
    out->frame_t_ns[static_cast<std::size_t>(k)] = c.t0_ns + dt * static_cast<TimeNs>(k) * out->imu_per_frame;
  return true;
}

bool write_sequence(const std::string& out_dir, const SequenceConfig& c, SequenceStats* stats, std::string* error) {
  const auto t_start = std::chrono::steady_clock::now();
  SequenceData data;
  if (!make_sequence_data(c, &data, error)) return false;
  const fs::path mav0 = fs::path(out_dir) / "mav0";
  std::error_code ec;
  if (fs::exists(mav0, ec)) {
    if (!c.overwrite) {
      *error = mav0.string() + " already exists (use --force to replace it)";
      return false;
    }
    fs::remove_all(mav0, ec);
    if (ec) {
      *error = "cannot remove " + mav0.string() + ": " + ec.message();
      return false;
    }
  }
  for (const char* d : {"cam0/data", "imu0", "state_groundtruth_estimate0"}) {
    fs::create_directories(mav0 / d, ec);
    if (ec) {
      *error = "cannot create " + (mav0 / d).string() + ": " + ec.message();
      return false;
    }
  }
  const std::size_t n_imu = data.imu.size();
  // Text files.
  std::string imu =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  std::string gt =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
      "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
      "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
  imu.reserve(n_imu * 140);
  gt.reserve(n_imu * 330);
  Eigen::Quaterniond q_prev(1, 0, 0, 0);
  for (std::size_t k = 0; k < n_imu; ++k) {
    const ImuSample& m = data.imu[k];
    put(&imu, m.t_ns);
    for (int a = 0; a < 3; ++a) imu += ',', put(&imu, m.gyro_rad_s[a]);
    for (int a = 0; a < 3; ++a) imu += ',', put(&imu, m.accel_m_s2[a]);
    imu += '\n';
    const sim::TrajectoryState& s = data.truth[k];
    Eigen::Quaterniond q(s.R_G_I);
    q.normalize();
    if (q.coeffs().dot(q_prev.coeffs()) < 0.0) q.coeffs() = -q.coeffs();  // continuous sign, w >= 0 at rest start
    q_prev = q;
    put(&gt, m.t_ns);
    for (int a = 0; a < 3; ++a) gt += ',', put(&gt, s.p_I_in_G[a]);
    for (const double v : {q.w(), q.x(), q.y(), q.z()}) gt += ',', put(&gt, v);
    for (int a = 0; a < 3; ++a) gt += ',', put(&gt, s.v_I_in_G[a]);
    for (int a = 0; a < 3; ++a) gt += ',', put(&gt, data.bias[k].b_g[a]);
    for (int a = 0; a < 3; ++a) gt += ',', put(&gt, data.bias[k].b_a[a]);
    gt += '\n';
  }
  std::string cam_csv = "#timestamp [ns],filename\r\n";  // EuRoC's cam0/data.csv ends lines with CRLF
  for (const TimeNs t : data.frame_t_ns) {
    put(&cam_csv, t);
    cam_csv += ',';
    put(&cam_csv, t);
    cam_csv += ".png\r\n";
  }
  std::string info = "# plv_render: how this sequence was made (docs/render.md)\n";
  info += "seed: " + std::to_string(c.seed) + "\nseconds: ";
  put(&info, c.seconds);
  if (c.trajectory.shape != TrajectoryShape::kSines)  // absent: sines (so the default's note is as before)
    info += std::string("\nshape: ") + to_string(c.trajectory.shape);
  info += "\nframes: " + std::to_string(data.frame_t_ns.size()) + "\nimu_samples: " + std::to_string(n_imu);
  info += "\nt0_ns: ";
  put(&info, c.t0_ns);
  info += "\nrest_s: ";
  put(&info, c.trajectory.rest_s);
  info += "  # at rest from t0 for this long (static initialization window)\nramp_s: ";
  put(&info, c.trajectory.ramp_s);
  info += "\npixel_noise_sigma: ";
  put(&info, static_cast<double>(c.pixel_noise_sigma));
  info += "\n";
  const std::pair<fs::path, const std::string*> files[] = {
      {mav0 / "imu0" / "data.csv", &imu},
      {mav0 / "state_groundtruth_estimate0" / "data.csv", &gt},
      {mav0 / "cam0" / "data.csv", &cam_csv},
  };
  for (const auto& f : files)
    if (!write_text(f.first, *f.second, error)) return false;
  if (!write_text(mav0 / "cam0" / "sensor.yaml", camera_yaml(c.camera, c.camera_rate_hz), error) ||
      !write_text(mav0 / "imu0" / "sensor.yaml", imu_yaml(c), error) ||
      !write_text(mav0 / "state_groundtruth_estimate0" / "sensor.yaml", groundtruth_yaml(), error) ||
      !write_text(mav0 / "body.yaml", "%YAML:1.0\ncomment: PLV rendered sequence (plv_render), EuRoC MAV layout\n",
                  error) ||
      !write_text(fs::path(out_dir) / "plv_render.yaml", info, error))
    return false;

  // Images: frames are handed out to threads one at a time; each is a pure function of its index.
  const auto t_images = std::chrono::steady_clock::now();
  RenderOptions ro;
  ro.pixel_noise_sigma = c.pixel_noise_sigma;
  ro.noise_seed = sim::stream_seed(c.seed, 0, sim::Stream::kPixelNoise);
  const Renderer renderer(c.camera, build_room_scene(c.seed), ro);
  if (!renderer.ok()) {
    *error = renderer.error();
    return false;
  }
  int threads = c.threads > 0 ? c.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, static_cast<int>(data.frame_t_ns.size())));
  std::atomic<int> next{0};
  std::mutex err_mutex;
  int err_frame = -1;
  std::string err_text;
  const fs::path img_dir = mav0 / "cam0" / "data";
  std::vector<double> render_ms(data.frame_t_ns.size(), 0.0), png_ms(data.frame_t_ns.size(), 0.0);
  const auto worker = [&] {
    Workspace ws = renderer.make_workspace();
    std::vector<std::uint8_t> img(static_cast<std::size_t>(c.camera.width) * c.camera.height);
    std::vector<std::uint8_t> png;
    for (;;) {
      const int k = next.fetch_add(1);
      if (k >= static_cast<int>(data.frame_t_ns.size())) return;
      Mat3 R_G_C;
      Vec3 p_C;
      camera_pose(c.camera, data.truth[static_cast<std::size_t>(k) * data.imu_per_frame], &R_G_C, &p_C);
      const double c0 = thread_cpu_ms();
      renderer.render(R_G_C, p_C, static_cast<std::uint64_t>(k), ws, img.data());
      const double c1 = thread_cpu_ms();
      std::string name;
      put(&name, data.frame_t_ns[static_cast<std::size_t>(k)]);
      std::string e;
      if (!write_png_gray8((img_dir / (name + ".png")).string(), img.data(), c.camera.width, c.camera.height, &png,
                           &e)) {
        const std::lock_guard<std::mutex> lock(err_mutex);
        if (err_frame < 0 || k < err_frame) {
          err_frame = k;
          err_text = e;
        }
        next.store(static_cast<int>(data.frame_t_ns.size()));
        return;
      }
      render_ms[static_cast<std::size_t>(k)] = c1 - c0;
      png_ms[static_cast<std::size_t>(k)] = thread_cpu_ms() - c1;
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (err_frame >= 0) {
    *error = err_text;
    return false;
  }
  const auto t_end = std::chrono::steady_clock::now();
  if (stats != nullptr) {
    stats->frames = static_cast<int>(data.frame_t_ns.size());
    stats->imu_samples = static_cast<int>(n_imu);
    stats->threads = threads;
    stats->wall_s = std::chrono::duration<double>(t_end - t_start).count();
    stats->images_wall_s = std::chrono::duration<double>(t_end - t_images).count();
    stats->render_cpu_ms = std::move(render_ms);
    stats->png_cpu_ms = std::move(png_ms);
  }
  return true;
}

}  // namespace plv::render
