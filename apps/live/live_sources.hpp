#pragma once
// The live sensors plv_live's configuration names: the V4L2 camera and the IMU (SocketCAN protocol or an
// ADIS16448 on spidev). Opening fails with a message naming the device and the step.
#include <memory>
#include <string>

#include "live_config.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::live {

struct LiveSources {
  std::unique_ptr<drivers::V4l2Camera> camera;
  std::unique_ptr<drivers::SpidevTransport> spi;  ///< the ADIS16448's bus (declared first: outlives imu)
  std::unique_ptr<platform::ImuSource> imu;
};

/// Opens cfg's camera and IMU into *out; false with *error naming what failed.
bool open_live_sources(const LiveConfig& cfg, LiveSources* out, std::string* error);

}  // namespace plv::live
