#include "plv/app/sequence_checks.hpp"

#include <cstdint>
#include <fstream>
#include <vector>

#include "plv/app/calibration_loader.hpp"
#include "plv/frontend/estimator_adapter.hpp"
#include "plv/health/stream_checks.hpp"

namespace plv::replay {
namespace {

using plv::health::Code;
using plv::health::Severity;

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

/// One warning per (file, reason) of the reader's dropped rows, with the count and the first line.
void record_read_log(const plv::drivers::euroc::ReadLog& log, plv::health::Registry& reg) {
  for (const plv::drivers::euroc::ReadLog::Tally& t : log.tallies) {
    if (t.gap) continue;  // gaps: check_streams reports them by the same rules, with their times
    const std::string src = short_source(t.file);
    reg.record(Code::kRowsDropped, Severity::kWarning, src.c_str(), plv::health::kNoTime,
               "%llu row(s) dropped by the reader: %s (first at %s:%d)", static_cast<unsigned long long>(t.count),
               t.reason.c_str(), t.file.c_str(), t.first_line);
  }
}

}  // namespace

bool png_size(const std::string& path, int* width, int* height, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  unsigned char h[24] = {};
  if (!f || !f.read(reinterpret_cast<char*>(h), sizeof h)) {
    *error = path + ": cannot read the PNG header";
    return false;
  }
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i) {
    if (h[i] != kSig[i]) {
      *error = path + ": not a PNG file (no PNG signature)";
      return false;
    }
  }
  if (h[12] != 'I' || h[13] != 'H' || h[14] != 'D' || h[15] != 'R') {
    *error = path + ": PNG without an IHDR chunk first";
    return false;
  }
  const std::uint32_t w = be32(h + 16), hh = be32(h + 20);
  if (w == 0 || hh == 0 || w > 0x7fffffffu || hh > 0x7fffffffu) {
    *error = path + ": PNG header gives an invalid size";
    return false;
  }
  *width = static_cast<int>(w);
  *height = static_cast<int>(hh);
  return true;
}

bool check_sequence(const plv::drivers::euroc::EurocSequence& seq, plv::health::Registry& reg) {
  const std::string cam_yaml = seq.mav0_dir + "/cam0/sensor.yaml", imu_yaml = seq.mav0_dir + "/imu0/sensor.yaml";
  const std::string calib_src = short_source(cam_yaml) + ", " + short_source(imu_yaml);
  check_loaded_calibration(seq.cam, seq.imu_calib, calib_src, reg);

  // The first image's size against the calibration (the camera source checks every frame it decodes).
  if (!seq.images.empty()) {
    int w = 0, h = 0;
    std::string err;
    const plv::health::CalibrationInput in = calibration_input(seq.cam, seq.imu_calib, calib_src.c_str());
    const std::string img_src = short_source(seq.images.front().path);
    if (png_size(seq.images.front().path, &w, &h, &err)) {
      plv::health::check_image_size(in, w, h, img_src.c_str(), reg);
    }  // unreadable: the camera source drops and counts it when it gets there
  }

  record_read_log(seq.log, reg);

  std::vector<plv::ImuSample> imu(seq.imu.size());
  for (std::size_t i = 0; i < seq.imu.size(); ++i) imu[i] = plv::frontend::to_estimator(seq.imu[i]);
  std::vector<plv::TimeNs> frames(seq.images.size());
  for (std::size_t i = 0; i < seq.images.size(); ++i) frames[i] = seq.images[i].t_ns;
  plv::health::StreamInput in;
  in.imu = imu.data();
  in.imu_count = imu.size();
  in.frames = frames.data();
  in.frame_count = frames.size();
  const std::string imu_src = short_source(seq.mav0_dir + "/imu0/data.csv");
  const std::string cam_src = short_source(seq.mav0_dir + "/cam0/data.csv");
  in.imu_source = imu_src.c_str();
  in.cam_source = cam_src.c_str();
  plv::health::StreamCheckConfig cfg;
  cfg.imu.stamps.rate_hz = seq.imu_calib.rate_hz;
  plv::health::check_streams(in, cfg, reg);
  return !reg.has_refusal();
}

}  // namespace plv::replay
