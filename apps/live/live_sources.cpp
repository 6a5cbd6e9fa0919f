#include "live_sources.hpp"

namespace plv::live {

bool open_live_sources(const LiveConfig& cfg, LiveSources* out, std::string* error) {
  out->camera = drivers::V4l2Camera::open(cfg.camera, error);
  if (!out->camera) return false;
  if (cfg.imu == ImuKind::kCan) {
    out->imu = drivers::CanImuSource::open(cfg.can, error);
  } else {
    out->spi = drivers::SpidevTransport::open(cfg.spi, error);
    if (out->spi) out->imu = drivers::Adis16448::open(*out->spi, platform::system_time_source(), cfg.adis, error);
  }
  return out->imu != nullptr;
}

}  // namespace plv::live
