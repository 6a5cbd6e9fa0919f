#include "plv/drivers/can_imu_source.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/errqueue.h>
#include <linux/net_tstamp.h>
#include <linux/sock_diag.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

namespace plv::drivers {

using platform::Clock;
using platform::ImuSample;
using platform::SourceStatus;

namespace {

TimeNs read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return platform::to_ns(ts);
}

const char* error_class_name(std::uint32_t cls) {
  if ((cls & CAN_ERR_BUSOFF) != 0U) return "bus off";
  if ((cls & CAN_ERR_RESTARTED) != 0U) return "controller restarted";
  if ((cls & CAN_ERR_CRTL) != 0U) return "controller problem (e.g. rx/tx overflow, error passive)";
  if ((cls & CAN_ERR_PROT) != 0U) return "protocol violation";
  if ((cls & CAN_ERR_ACK) != 0U) return "no acknowledge";
  if ((cls & CAN_ERR_TRX) != 0U) return "transceiver";
  if ((cls & CAN_ERR_TX_TIMEOUT) != 0U) return "tx timeout";
  if ((cls & CAN_ERR_LOSTARB) != 0U) return "lost arbitration";
  if ((cls & CAN_ERR_BUSERROR) != 0U) return "bus error";
  return "other";
}

}  // namespace

CanImuSource::CanImuSource(int fd, const CanImuConfig& config)
    : fd_(fd), cfg_(config), sync_(config.sync), device_time_(32) {
  last_valid_mono_ = Clock::now();
}

CanImuSource::~CanImuSource() {
  if (fd_ >= 0) ::close(fd_);
}

std::unique_ptr<CanImuSource> CanImuSource::adopt(int fd, const CanImuConfig& config) {
  return std::unique_ptr<CanImuSource>(new CanImuSource(fd, config));
}

std::unique_ptr<CanImuSource> CanImuSource::open(const CanImuConfig& config, std::string* error) {
  auto fail = [&](const char* what, int err) {
    if (error != nullptr) {
      *error = "CAN IMU on '" + config.interface + "': " + what + (err != 0 ? ": " : "") +
               (err != 0 ? std::strerror(err) : "");
    }
    return std::unique_ptr<CanImuSource>();
  };
  if (config.interface.empty() || config.interface.size() >= IFNAMSIZ) return fail("bad interface name", 0);
  if (config.base_id > 0x7FF - canimu::kFdOffset) return fail("base id must be <= 0x7F7 (11-bit ids)", 0);
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return fail("socket(PF_CAN, SOCK_RAW, CAN_RAW) failed (no SocketCAN in this kernel?)", errno);
  auto fail_close = [&](const char* what, int err) {
    ::close(fd);
    return fail(what, err);
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, config.interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return fail_close("unknown network interface", errno);
  const int ifindex = ifr.ifr_ifindex;
  if (config.fd) {
    if (::ioctl(fd, SIOCGIFMTU, &ifr) < 0) return fail_close("SIOCGIFMTU", errno);
    if (ifr.ifr_mtu != CANFD_MTU)
      return fail_close("CAN FD requested but the interface's MTU is not CANFD_MTU (72)", 0);
    const int on = 1;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
      return fail_close("setsockopt(CAN_RAW_FD_FRAMES)", errno);
    }
  }
  // Only the protocol's standard data frames pass the kernel filter (no extended, no remote frames).
  can_filter filters[4];
  const std::uint32_t offsets[4] = {canimu::kGyroOffset, canimu::kAccelOffset, canimu::kTimeOffset, canimu::kFdOffset};
  const int n_filters = config.fd ? 4 : 3;
  for (int i = 0; i < n_filters; ++i) {
    filters[i].can_id = config.base_id + offsets[i];
    filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, static_cast<socklen_t>(n_filters * sizeof filters[0])) <
      0) {
    return fail_close("setsockopt(CAN_RAW_FILTER)", errno);
  }
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0) {
    return fail_close("setsockopt(CAN_RAW_ERR_FILTER)", errno);
  }
  const int ts_flags = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPING, &ts_flags, sizeof ts_flags) < 0) {
    return fail_close("setsockopt(SO_TIMESTAMPING)", errno);
  }
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) < 0)
    return fail_close("setsockopt(SO_RXQ_OVFL)", errno);
  if (config.receive_buffer_bytes > 0 &&
      ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &config.receive_buffer_bytes, sizeof config.receive_buffer_bytes) < 0) {
    return fail_close("setsockopt(SO_RCVBUF)", errno);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail_close("bind", errno);
  return std::unique_ptr<CanImuSource>(new CanImuSource(fd, config));
}

TimeNs CanImuSource::realtime_to_monotonic(TimeNs realtime_ns) {
  const TimeNs now = Clock::now();
  if (rt_offset_at_ == 0 || now - rt_offset_at_ > kNsPerS) {
    // The offset from the tightest of three REALTIME / MONOTONIC / REALTIME brackets.
    TimeNs best_width = 0;
    for (int i = 0; i < 3; ++i) {
      const TimeNs r1 = read_clock(CLOCK_REALTIME);
      const TimeNs m = read_clock(CLOCK_MONOTONIC);
      const TimeNs r2 = read_clock(CLOCK_REALTIME);
      if (i == 0 || r2 - r1 < best_width) {
        best_width = r2 - r1;
        rt_offset_ = m - (r1 + (r2 - r1) / 2);
      }
    }
    rt_offset_at_ = now;
  }
  return realtime_ns + rt_offset_;
}

platform::SourceStats CanImuSource::stats() const { return stats_; }

void CanImuSource::update_overflow(std::uint32_t drops) {
  // The socket's drop counter (sk_drops) only grows; it wraps at 2^32.
  if (drops == last_overflow_) return;
  can_.kernel_overflow += static_cast<std::uint32_t>(drops - last_overflow_);
  last_overflow_ = drops;
  error_.set("CAN IMU on '%s': kernel receive queue overflowed (%llu frames so far)", cfg_.interface.c_str(),
             static_cast<unsigned long long>(can_.kernel_overflow));
}

void CanImuSource::poll_overflow() {
  // SO_RXQ_OVFL stamps a frame with the drop count at the time it was queued, so drops after the last
  // queued frame show only with the next frame; when the queue is empty, ask the socket directly.
  std::uint32_t meminfo[SK_MEMINFO_VARS] = {};
  socklen_t len = sizeof meminfo;
  if (::getsockopt(fd_, SOL_SOCKET, SO_MEMINFO, meminfo, &len) == 0 && len > SK_MEMINFO_DROPS * sizeof(std::uint32_t)) {
    update_overflow(meminfo[SK_MEMINFO_DROPS]);
  }
}

SourceStatus CanImuSource::read(ImuSample* out, TimeNs timeout_ns) {
  if (fatal_) {
    ++stats_.errors;
    return SourceStatus::kError;
  }
  const TimeNs deadline = Clock::now() + (timeout_ns > 0 ? timeout_ns : 0);
  for (;;) {
    const Got g = receive_one(out);
    if (g == Got::kSample) return SourceStatus::kOk;
    if (g == Got::kEnd) return SourceStatus::kEnd;
    if (g == Got::kFatal) {
      fatal_ = true;
      ++stats_.errors;
      return SourceStatus::kError;
    }
    if (g == Got::kNothing) continue;  // consumed a frame that did not complete a sample
    poll_overflow();
    const TimeNs now = Clock::now();
    if (now - last_valid_mono_ > cfg_.silence_ns && !silent_reported_) {
      silent_reported_ = true;
      ++can_.silent_periods;
      error_.set("CAN IMU on '%s': no valid sample for %.0f ms", cfg_.interface.c_str(),
                 static_cast<double>(now - last_valid_mono_) / 1e6);
    }
    const TimeNs left = deadline - now;
    if (left <= 0) return SourceStatus::kTimeout;
    pollfd pfd{fd_, POLLIN, 0};
    const timespec ts = platform::to_timespec(left);
    const int r = ::ppoll(&pfd, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) {
      error_.set("CAN IMU on '%s': poll: %s", cfg_.interface.c_str(), std::strerror(errno));
      fatal_ = true;
      ++stats_.errors;
      return SourceStatus::kError;
    }
    if (r > 0 && (pfd.revents & POLLNVAL) != 0) {
      error_.set("CAN IMU on '%s': socket is not open", cfg_.interface.c_str());
      fatal_ = true;
      ++stats_.errors;
      return SourceStatus::kError;
    }
  }
}

CanImuSource::Got CanImuSource::receive_one(ImuSample* out) {
  canfd_frame raw{};
  iovec iov{&raw, sizeof raw};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(scm_timestamping)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return Got::kEmpty;
    error_.set("CAN IMU on '%s': recvmsg: %s", cfg_.interface.c_str(), std::strerror(errno));
    return Got::kFatal;
  }
  if (n == 0) {
    error_.set("CAN IMU on '%s': socket closed", cfg_.interface.c_str());
    return Got::kEnd;
  }
  ++can_.frames;
  TimeNs rx_mono = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPING && c->cmsg_len >= CMSG_LEN(sizeof(scm_timestamping))) {
      scm_timestamping st{};
      std::memcpy(&st, CMSG_DATA(c), sizeof st);
      if (st.ts[0].tv_sec != 0 || st.ts[0].tv_nsec != 0) rx_mono = realtime_to_monotonic(platform::to_ns(st.ts[0]));
    } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      update_overflow(drops);
    }
  }
  if (rx_mono == 0) {
    ++can_.no_rx_timestamp;
    rx_mono = Clock::now();
  }
  canimu::Frame f;
  if (n == static_cast<ssize_t>(CAN_MTU) && raw.len <= CAN_MAX_DLEN) {
    f.fd = false;
  } else if (n == static_cast<ssize_t>(CANFD_MTU) && raw.len <= CANFD_MAX_DLEN) {
    f.fd = true;
  } else {
    ++can_.wrong_length;
    error_.set("CAN IMU on '%s': read of %zd bytes (len %u) is neither a CAN nor a CAN FD frame",
               cfg_.interface.c_str(), n, static_cast<unsigned>(raw.len));
    return Got::kNothing;
  }
  f.can_id = raw.can_id;
  f.len = raw.len;
  std::memcpy(f.data.data(), raw.data, f.len);
  return handle_frame(f, rx_mono, out);
}

CanImuSource::Got CanImuSource::handle_frame(const canimu::Frame& f, TimeNs rx_mono, ImuSample* out) {
  const canimu::Part p = canimu::decode(f, cfg_.base_id);
  auto reject = [&](std::uint64_t* counter) {
    ++*counter;
    error_.set("CAN IMU on '%s': dropped frame id 0x%X len %u: %s", cfg_.interface.c_str(),
               static_cast<unsigned>(f.can_id), static_cast<unsigned>(f.len), canimu::part_kind_name(p.kind));
    return Got::kNothing;
  };
  switch (p.kind) {
    case canimu::PartKind::kUnknownId: return reject(&can_.unknown_id);
    case canimu::PartKind::kWrongLength: return reject(&can_.wrong_length);
    case canimu::PartKind::kBadVersion: return reject(&can_.bad_version);
    case canimu::PartKind::kNonFinite: return reject(&can_.non_finite);
    case canimu::PartKind::kRemote: return reject(&can_.remote);
    case canimu::PartKind::kErrorFrame:
      ++can_.error_frames;
      error_.set("CAN IMU on '%s': error frame, class 0x%X (%s)", cfg_.interface.c_str(),
                 static_cast<unsigned>(p.error_class), error_class_name(p.error_class));
      return Got::kNothing;
    case canimu::PartKind::kFdSample: return deliver(p.fd, rx_mono, true, out);
    case canimu::PartKind::kGyro:
    case canimu::PartKind::kAccel:
    case canimu::PartKind::kTime: {
      canimu::Group g;
      const std::uint64_t before = assembler_.incomplete_groups();
      const bool complete = assembler_.feed(p, &g);
      if (assembler_.incomplete_groups() != before) {
        can_.incomplete_groups = assembler_.incomplete_groups();
        error_.set("CAN IMU on '%s': incomplete frame group discarded (%llu so far)", cfg_.interface.c_str(),
                   static_cast<unsigned long long>(can_.incomplete_groups));
      }
      if (!complete) return Got::kNothing;
      return deliver(g.sample, rx_mono, false, out);
    }
  }
  return Got::kNothing;
}

CanImuSource::Got CanImuSource::deliver(const canimu::WireSample& s, TimeNs rx_mono, bool fd, ImuSample* out) {
  // Device time: whole wraps of the 32-bit microsecond counter resolved with the host's elapsed time.
  const std::int64_t device_us = have_sample_ ? device_time_.unwrap(s.device_time_us, (rx_mono - last_rx_mono_) / 1000)
                                              : device_time_.unwrap(s.device_time_us);
  // Sequence: gaps longer than the counter's range resolved with the device time and the sample period.
  platform::CounterUnwrapper& su = fd ? seq16_ : seq8_;
  std::int64_t seq = 0;
  std::int64_t expected = 0;
  // The hint needs a plausible IMU sample period (<= 2 kHz): a faster burst (a replay or a test sending
  // back to back) has no steady period, and one stall in it would look like a wrap of lost samples.
  if (have_sample_ && last_was_fd_ == fd && period_us_ >= 500.0) {
    expected = static_cast<std::int64_t>(std::llround(static_cast<double>(device_us - last_device_us_) / period_us_));
  }
  if (expected > su.modulus() / 2) {  // a gap that may exceed the counter's range
    seq = su.unwrap(s.seq, expected);
  } else {
    seq = su.unwrap(s.seq);
  }
  if (have_sample_ && last_was_fd_ == fd) {
    const std::int64_t step = seq - last_seq_;
    if (step > 1) {
      can_.sequence_gaps += static_cast<std::uint64_t>(step - 1);
      stats_.dropped += static_cast<std::uint64_t>(step - 1);
    } else if (step == 1 && device_us > last_device_us_) {
      const auto dt = static_cast<double>(device_us - last_device_us_);
      period_us_ = period_us_ > 0.0 ? 0.9 * period_us_ + 0.1 * dt : dt;
    }
  }
  have_sample_ = true;
  last_was_fd_ = fd;
  last_seq_ = seq;
  last_device_us_ = device_us;
  last_rx_mono_ = rx_mono;

  if (s.flags != 0) {
    ++can_.flagged;
    ++stats_.dropped;
    error_.set("CAN IMU on '%s': sample %lld flagged by the device (0x%02X: %s)", cfg_.interface.c_str(),
               static_cast<long long>(seq), s.flags,
               (s.flags & canimu::kFlagSaturated) != 0 ? "saturated" : "device fault");
    return Got::kNothing;
  }
  const TimeNs device_ns = device_us * 1000;
  if (!sync_.add(device_ns, rx_mono)) {
    // An implausibly early arrival only keeps the point out of the clock fit: the sample's own device
    // time is fine and is mapped as usual. A device time that does not increase is not.
    if (sync_.last_rejection() != platform::ClockSync::Rejection::kOutlier || !sync_.has_offset()) {
      ++can_.sync_rejected;
      ++stats_.dropped;
      error_.set("CAN IMU on '%s': sample %lld has a device time that does not increase (dropped)",
                 cfg_.interface.c_str(), static_cast<long long>(seq));
      return Got::kNothing;
    }
    ++can_.sync_outliers;
  }
  TimeNs stamp = sync_.to_host(device_ns);
  if (stats_.delivered > 0 && stamp <= last_stamp_) stamp = last_stamp_ + 1;  // strictly increasing
  last_stamp_ = stamp;
  out->t_ns = stamp;
  out->gyro_rad_s = s.gyro_rad_s;
  out->accel_m_s2 = s.accel_m_s2;
  out->sequence = static_cast<std::uint64_t>(seq);
  ++stats_.delivered;
  last_valid_mono_ = Clock::now();
  silent_reported_ = false;
  return Got::kSample;
}

}  // namespace plv::drivers
