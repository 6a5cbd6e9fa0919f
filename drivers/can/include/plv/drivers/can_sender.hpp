#pragma once
// Sending side of the IMU-over-CAN protocol on a CAN_RAW socket: used by the plv_can_imu_sender app
// (feeds a bus from a dataset's IMU file) and by the kernel tests.
#include <cstdint>
#include <memory>
#include <string>

#include "plv/drivers/can_imu_protocol.hpp"

namespace plv::drivers {

class CanRawSender {
 public:
  /// Opens a CAN_RAW socket bound to `interface` (CAN FD frames enabled if fd). nullptr + *error on failure.
  static std::unique_ptr<CanRawSender> open(const std::string& interface, bool fd, std::string* error);
  ~CanRawSender();
  CanRawSender(const CanRawSender&) = delete;
  CanRawSender& operator=(const CanRawSender&) = delete;

  /// Sends one frame. A full transmit queue (ENOBUFS) is waited out for up to 50 ms (counted in
  /// queue_full_waits()); any other failure returns false with *error set.
  bool send(const canimu::Frame& f, std::string* error);
  std::uint64_t queue_full_waits() const { return queue_full_waits_; }

 private:
  CanRawSender(int fd, std::string interface) : fd_(fd), interface_(std::move(interface)) {}
  int fd_;
  std::string interface_;
  std::uint64_t queue_full_waits_ = 0;
};

}  // namespace plv::drivers
