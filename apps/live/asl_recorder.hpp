#pragma once
// Writes a live run as an ASL (EuRoC) folder, so it can be replayed exactly by the EuRoC source:
//   ROOT/mav0/imu0/data.csv   #timestamp [ns],w_RS_S_x..z [rad s^-1],a_RS_S_x..z [m s^-2] (%.17g: exact)
//   ROOT/mav0/cam0/data.csv   #timestamp [ns],filename
//   ROOT/mav0/cam0/data/<timestamp>.png   8-bit grey, lossless
//   ROOT/mav0/{cam0,imu0}/sensor.yaml     copies of the calibration files, if given
// Timestamps are the drivers' plv time (CLOCK_MONOTONIC ns; camera: mid-exposure).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "plv/platform/sensor_source.hpp"

namespace plv::live {

/// Writes one 8-bit grey image (stride = width) to path; false + *error on failure.
using ImageWriter = bool (*)(const std::string& path, const std::uint8_t* grey, std::uint32_t width,
                             std::uint32_t height, std::string* error);

class AslRecorder {
 public:
  /// Creates ROOT/mav0/... (ROOT/mav0 must not exist yet: a recording is never overwritten).
  static std::unique_ptr<AslRecorder> create(const std::string& root, ImageWriter writer, const std::string& cam_yaml,
                                             const std::string& imu_yaml, std::string* error);
  ~AslRecorder();
  AslRecorder(const AslRecorder&) = delete;
  AslRecorder& operator=(const AslRecorder&) = delete;

  bool add_imu(const platform::ImuSample& s, std::string* error);
  bool add_image(const platform::ImageMeta& m, const std::uint8_t* grey, std::string* error);
  /// Flushes and closes the CSV files.
  bool finish(std::string* error);

  std::uint64_t imu_rows() const { return imu_rows_; }
  std::uint64_t images() const { return images_; }

 private:
  AslRecorder(std::string mav0, ImageWriter w) : mav0_(std::move(mav0)), writer_(w) {}
  std::string mav0_;
  ImageWriter writer_;
  std::FILE* imu_ = nullptr;
  std::FILE* cam_ = nullptr;
  std::uint64_t imu_rows_ = 0;
  std::uint64_t images_ = 0;
};

}  // namespace plv::live
