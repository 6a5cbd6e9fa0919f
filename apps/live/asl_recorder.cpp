#include "asl_recorder.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace plv::live {

namespace {

bool make_dir(const std::string& path, std::string* error) {
  if (::mkdir(path.c_str(), 0755) == 0 || errno == EEXIST) return true;
  *error = path + ": mkdir: " + std::strerror(errno);
  return false;
}

bool copy_file(const std::string& from, const std::string& to, std::string* error) {
  std::ifstream in(from, std::ios::binary);
  if (!in) {
    *error = from + ": cannot open calibration file: " + std::strerror(errno);
    return false;
  }
  std::ofstream out(to, std::ios::binary);
  out << in.rdbuf();
  if (!out) {
    *error = to + ": cannot write";
    return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<AslRecorder> AslRecorder::create(const std::string& root, ImageWriter writer,
                                                 const std::string& cam_yaml, const std::string& imu_yaml,
                                                 std::string* error) {
  if (root.empty() || writer == nullptr) {
    *error = "recorder: empty path or no image writer";
    return nullptr;
  }
  const std::string mav0 = root + "/mav0";
  struct stat st {};
  if (::stat(mav0.c_str(), &st) == 0) {
    *error = mav0 + ": exists already (a recording is never overwritten)";
    return nullptr;
  }
  for (const std::string& d : {root, mav0, mav0 + "/imu0", mav0 + "/cam0", mav0 + "/cam0/data"}) {
    if (!make_dir(d, error)) return nullptr;
  }
  if (!cam_yaml.empty() && !copy_file(cam_yaml, mav0 + "/cam0/sensor.yaml", error)) return nullptr;
  if (!imu_yaml.empty() && !copy_file(imu_yaml, mav0 + "/imu0/sensor.yaml", error)) return nullptr;
  std::unique_ptr<AslRecorder> r(new AslRecorder(mav0, writer));
  r->imu_ = std::fopen((mav0 + "/imu0/data.csv").c_str(), "w");
  r->cam_ = std::fopen((mav0 + "/cam0/data.csv").c_str(), "w");
  if (r->imu_ == nullptr || r->cam_ == nullptr) {
    *error = mav0 + ": cannot create data.csv: " + std::strerror(errno);
    return nullptr;
  }
  std::fprintf(r->imu_,
               "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
               "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n");
  std::fprintf(r->cam_, "#timestamp [ns],filename\n");
  return r;
}

AslRecorder::~AslRecorder() {
  if (imu_ != nullptr) std::fclose(imu_);
  if (cam_ != nullptr) std::fclose(cam_);
}

bool AslRecorder::add_imu(const platform::ImuSample& s, std::string* error) {
  if (imu_ == nullptr) {
    *error = "recorder: finished";
    return false;
  }
  const int n =
      std::fprintf(imu_, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", static_cast<long long>(s.t_ns), s.gyro_rad_s[0],
                   s.gyro_rad_s[1], s.gyro_rad_s[2], s.accel_m_s2[0], s.accel_m_s2[1], s.accel_m_s2[2]);
  if (n < 0) {
    *error = mav0_ + "/imu0/data.csv: write failed: " + std::strerror(errno);
    return false;
  }
  ++imu_rows_;
  return true;
}

bool AslRecorder::add_image(const platform::ImageMeta& m, const std::uint8_t* grey, std::string* error) {
  if (cam_ == nullptr) {
    *error = "recorder: finished";
    return false;
  }
  if (m.stride != m.width) {
    *error = "recorder: image stride must equal its width";
    return false;
  }
  const std::string file = std::to_string(m.t_ns) + ".png";
  if (!writer_(mav0_ + "/cam0/data/" + file, grey, m.width, m.height, error)) return false;
  if (std::fprintf(cam_, "%lld,%s\n", static_cast<long long>(m.t_ns), file.c_str()) < 0) {
    *error = mav0_ + "/cam0/data.csv: write failed: " + std::strerror(errno);
    return false;
  }
  ++images_;
  return true;
}

bool AslRecorder::finish(std::string* error) {
  bool ok = true;
  for (std::FILE** f : {&imu_, &cam_}) {
    if (*f != nullptr && std::fclose(*f) != 0) {
      *error = mav0_ + ": closing a data.csv failed: " + std::strerror(errno);
      ok = false;
    }
    *f = nullptr;
  }
  return ok;
}

}  // namespace plv::live
