// plv_can_imu_sender: replays an ASL (EuRoC) imu0/data.csv onto a CAN interface in the PLV
// IMU-over-CAN protocol (docs/drivers.md), paced in real time, so a CAN bus can be fed from a dataset.
//
//   plv_can_imu_sender --iface vcan0 --csv MH_01_easy/mav0/imu0/data.csv [--fd] [--base-id 0x100]
//                      [--speed 1.0] [--max N]                                  (--help: every option)
//
// The device clock is the dataset's timestamp in microseconds (wrapping at 2^32 like a real device's
// counter). Rows: timestamp [ns], w_x, w_y, w_z [rad/s], a_x, a_y, a_z [m/s^2]; '#' lines are comments.
#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include "plv/cli/cli.hpp"
#include "plv/drivers/can_imu_protocol.hpp"
#include "plv/drivers/can_sender.hpp"
#include "plv/platform/clock.hpp"

namespace {

using plv::drivers::CanRawSender;
namespace canimu = plv::drivers::canimu;

struct Options {
  std::string iface = "vcan0";
  std::string csv;
  bool fd = false;
  std::uint32_t base_id = canimu::kDefaultBaseId;
  double speed = 1.0;
  long long max_samples = -1;  ///< -1: every row
};

/// std::nullopt: parsed into o. Otherwise the exit status (0 after --help, 2 on a bad command line).
std::optional<int> parse(int argc, char** argv, Options& o) {
  CLI::App app{
      "Replays an ASL (EuRoC) imu0/data.csv onto a CAN interface in the PLV IMU-over-CAN protocol "
      "(docs/drivers.md), paced in real time. The device clock is the dataset's timestamp in microseconds "
      "(wrapping at 2^32). Rows: timestamp [ns], w_x, w_y, w_z [rad/s], a_x, a_y, a_z [m/s^2]; '#' lines are "
      "comments. Exit status 1: unreadable or malformed CSV (file:line named), or a CAN error.",
      "plv_can_imu_sender"};
  plv::cli::setup(app);
  app.add_option("--iface", o.iface, "CAN network interface (e.g. vcan0, can0)")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            // Linux interface names: IFNAMSIZ (16) bytes including the terminating NUL.
            if (s.empty() || s.size() > 15) return "'" + s + "' is not an interface name (1..15 characters)";
            return {};
          },
          ""))
      ->type_name("IF");
  app.add_option("--csv", o.csv, "the ASL imu0/data.csv to replay")
      ->required()
      ->check(CLI::ExistingFile)
      ->type_name("CSV");
  app.add_flag("--fd", o.fd,
               "CAN FD: one 32-byte frame per sample (default: classic CAN, three 8-byte frames per sample)");
  char base[16];
  std::snprintf(base, sizeof base, "0x%X", static_cast<unsigned>(canimu::kDefaultBaseId));
  app.add_option("--base-id", o.base_id,
                 "CAN identifier of the first frame (decimal or 0x hex); the protocol uses ids up to base + 8, "
                 "all within the 11-bit range")
      ->transform(plv::cli::unsigned_integer(0, 0x7FF - canimu::kFdOffset, true))
      ->default_str(base)
      ->type_name("ID");
  app.add_option("--speed", o.speed, "replay speed factor: 2 replays twice as fast as recorded")
      ->transform(plv::cli::positive())
      ->type_name("X");
  app.add_option("--max", o.max_samples, "stop after N samples (default: every row)")
      ->transform(plv::cli::integer(1, std::numeric_limits<long long>::max()))
      ->default_str("")
      ->type_name("N");
  return plv::cli::parse(app, argc, argv);
}

// One CSV row: 7 comma-separated numbers. Returns false with *why on a malformed row.
bool parse_row(const std::string& line, long long* t_ns, double v[6], std::string* why) {
  const char* p = line.c_str();
  char* end = nullptr;
  errno = 0;
  *t_ns = std::strtoll(p, &end, 10);
  if (end == p || errno != 0 || *t_ns < 0) {
    *why = "bad timestamp";
    return false;
  }
  p = end;
  for (int i = 0; i < 6; ++i) {
    while (*p == ' ') ++p;
    if (*p != ',') {
      *why = "expected 7 comma-separated columns";
      return false;
    }
    ++p;
    v[i] = std::strtod(p, &end);
    if (end == p || !(v[i] == v[i]) || v[i] > 1e6 || v[i] < -1e6) {
      *why = "bad number in column " + std::to_string(i + 2);
      return false;
    }
    p = end;
  }
  while (*p == ' ' || *p == '\r') ++p;
  if (*p != '\0') {
    *why = "trailing characters";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const auto rc = parse(argc, argv, o)) return *rc;

  std::ifstream in(o.csv);
  if (!in) {
    std::fprintf(stderr, "error: cannot open %s: %s\n", o.csv.c_str(), std::strerror(errno));
    return 1;
  }
  std::string err;
  auto tx = CanRawSender::open(o.iface, o.fd, &err);
  if (!tx) {
    std::fprintf(stderr, "error: %s\n", err.c_str());
    return 1;
  }

  std::string line;
  long long line_no = 0;
  long long sent = 0;
  long long flagged = 0;
  long long first_t = -1;
  plv::TimeNs start_host = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    long long t_ns = 0;
    double v[6];
    std::string why;
    if (!parse_row(line, &t_ns, v, &why)) {
      std::fprintf(stderr, "error: %s:%lld: %s\n", o.csv.c_str(), line_no, why.c_str());
      return 1;
    }
    if (first_t < 0) {
      first_t = t_ns;
      start_host = plv::platform::Clock::now();
    }
    if (t_ns < first_t) {
      std::fprintf(stderr, "error: %s:%lld: timestamp goes backwards\n", o.csv.c_str(), line_no);
      return 1;
    }
    // Pace: sample time relative to the first row, scaled by --speed, on CLOCK_MONOTONIC.
    // A tiny --speed can push the deadline beyond the int64 ns clock (2^63 ns: 292 years); the cast
    // would then be undefined.
    const double rel_ns = static_cast<double>(t_ns - first_t) / o.speed;
    if (!(rel_ns < 0.5 * static_cast<double>(std::numeric_limits<plv::TimeNs>::max()))) {
      std::fprintf(stderr, "error: %s:%lld: at --speed %g this sample is due in more than 146 years\n", o.csv.c_str(),
                   line_no, o.speed);
      return 1;
    }
    const auto due = start_host + static_cast<plv::TimeNs>(rel_ns);
    const timespec ts = plv::platform::to_timespec(due);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    canimu::WireSample s;
    s.seq = static_cast<std::uint16_t>(sent & 0xFFFF);
    s.device_time_us = static_cast<std::uint32_t>((t_ns / 1000) & 0xFFFFFFFFLL);
    s.gyro_rad_s = {v[0], v[1], v[2]};
    s.accel_m_s2 = {v[3], v[4], v[5]};
    bool ok = true;
    if (o.fd) {
      canimu::Frame f;
      canimu::encode_fd(s, o.base_id, &f);
      ok = tx->send(f, &err);
    } else {
      std::array<canimu::Frame, 3> f;
      if (canimu::encode_classic(s, o.base_id, &f) != 0) ++flagged;
      for (const auto& x : f) ok = ok && tx->send(x, &err);
    }
    if (!ok) {
      std::fprintf(stderr, "error: sample %lld (%s:%lld): %s\n", sent, o.csv.c_str(), line_no, err.c_str());
      return 1;
    }
    ++sent;
    if (o.max_samples >= 0 && sent >= o.max_samples) break;
  }
  std::printf("sent %lld samples from %s on %s (%s), %lld flagged saturated, %llu transmit-queue waits\n", sent,
              o.csv.c_str(), o.iface.c_str(), o.fd ? "CAN FD" : "classic CAN", flagged,
              static_cast<unsigned long long>(tx->queue_full_waits()));
  return 0;
}
