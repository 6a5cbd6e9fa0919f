#include "plv/drivers/adis16448.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace plv::drivers {

using platform::ImuSample;
using platform::SourceStatus;

namespace adis16448 {

std::uint16_t burst_crc(const std::uint16_t* words11) {
  std::uint16_t crc = 0xFFFF;
  auto feed_byte = [&crc](unsigned byte) {
    for (int b = 0; b < 8; ++b, byte >>= 1U) {
      if (((crc ^ byte) & 1U) != 0U) {
        crc = static_cast<std::uint16_t>((crc >> 1U) ^ 0x1021U);
      } else {
        crc = static_cast<std::uint16_t>(crc >> 1U);
      }
    }
  };
  for (int i = 0; i < 11; ++i) {
    feed_byte(words11[i] & 0xFFU);  // low byte first
    feed_byte(static_cast<unsigned>(words11[i] >> 8U));
  }
  crc = static_cast<std::uint16_t>(~crc);
  return static_cast<std::uint16_t>((crc << 8U) | (crc >> 8U));
}

const char* describe_diag(std::uint16_t diag, char* buf, std::size_t n) {
  static const char* const kAxis[6] = {"gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z"};
  std::size_t used = 0;
  auto add = [&](const char* s) {
    const int w = std::snprintf(buf + used, n - used, "%s%s", used == 0 ? "" : ", ", s);
    if (w > 0) used = std::min(n - 1, used + static_cast<std::size_t>(w));
  };
  if (n == 0) return buf;
  buf[0] = '\0';
  if ((diag & kDiagSpiFail) != 0U) add("SPI communication failure");
  if ((diag & kDiagFlashFail) != 0U) add("flash checksum failure");
  if ((diag & kDiagSelfTestFail) != 0U) add("self-test failure");
  for (int a = 0; a < 6; ++a) {
    if ((diag & (1U << (10 + a))) != 0U) add(kAxis[a]);
  }
  if ((diag & kDiagMagFail) != 0U) add("magnetometer test failure");
  if ((diag & kDiagBaroFail) != 0U) add("barometer test failure");
  if (used == 0) add("no error");
  return buf;
}

}  // namespace adis16448

using namespace adis16448;

bool adis_read_register(SpiTransport& spi, std::uint8_t reg, std::uint16_t* value) {
  const std::uint16_t tx[2] = {static_cast<std::uint16_t>((reg & 0x7FU) << 8U), 0};
  std::uint16_t rx[2] = {};
  if (!spi.transfer(tx, rx, 2, false)) return false;
  *value = rx[1];
  return true;
}

namespace {
bool write_byte(SpiTransport& spi, std::uint8_t addr, std::uint8_t data) {
  const std::uint16_t tx[1] = {static_cast<std::uint16_t>(0x8000U | ((addr & 0x7FU) << 8U) | data)};
  std::uint16_t rx[1] = {};
  return spi.transfer(tx, rx, 1, false);
}
}  // namespace

bool adis_write_register(SpiTransport& spi, std::uint8_t reg, std::uint16_t value) {
  return write_byte(spi, reg, static_cast<std::uint8_t>(value & 0xFFU)) &&
         write_byte(spi, static_cast<std::uint8_t>(reg + 1U), static_cast<std::uint8_t>(value >> 8U));
}

std::unique_ptr<Adis16448> Adis16448::open(SpiTransport& spi, platform::TimeSource& time, const Adis16448Config& cfg,
                                           std::string* error) {
  auto fail = [&](const std::string& what) {
    if (error != nullptr) *error = "ADIS16448: " + what;
    return std::unique_ptr<Adis16448>();
  };
  auto transport_fail = [&](const char* step) { return fail(std::string(step) + ": " + spi.error()); };
  if (cfg.poll_period_ns <= 0 && cfg.data_ready == nullptr) return fail("poll period must be > 0");
  // Software reset and its recovery time.
  if (!write_byte(spi, kGlobCmd, static_cast<std::uint8_t>(kGlobReset))) return transport_fail("reset");
  time.sleep_until(time.now() + 90 * kNsPerMs);
  std::uint16_t prod = 0;
  if (!adis_read_register(spi, kProdId, &prod)) return transport_fail("reading PROD_ID");
  if (prod != kProdIdValue) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "PROD_ID reads 0x%04X, expected 0x%04X%s", prod, kProdIdValue,
                  prod == 0x0000 || prod == 0xFFFF ? " (nothing answering on the bus?)" : " (another part?)");
    return fail(msg);
  }
  char diag_text[192];
  if (cfg.self_test) {
    std::uint16_t msc = 0;
    if (!adis_read_register(spi, kMscCtrl, &msc)) return transport_fail("reading MSC_CTRL");
    if (!adis_write_register(spi, kMscCtrl, static_cast<std::uint16_t>(msc | kMscSelfTest))) {
      return transport_fail("starting the self-test");
    }
    const TimeNs give_up = time.now() + 1000 * kNsPerMs;
    time.sleep_until(time.now() + 50 * kNsPerMs);
    for (;;) {
      if (!adis_read_register(spi, kMscCtrl, &msc)) return transport_fail("polling the self-test");
      if ((msc & kMscSelfTest) == 0U) break;
      if (time.now() > give_up) return fail("self-test did not complete within 1 s (MSC_CTRL bit 10 stays set)");
      time.sleep_until(time.now() + 10 * kNsPerMs);
    }
    std::uint16_t diag = 0;
    if (!adis_read_register(spi, kDiagStat, &diag)) return transport_fail("reading DIAG_STAT");
    if ((diag & (kDiagSelfTestFail | kDiagAxisSelfTestMask)) != 0U) {
      char msg[256];
      std::snprintf(msg, sizeof msg, "self-test failed: DIAG_STAT 0x%04X (%s)", diag,
                    describe_diag(diag, diag_text, sizeof diag_text));
      return fail(msg);
    }
  }
  std::uint16_t msc = 0;
  if (!adis_read_register(spi, kMscCtrl, &msc)) return transport_fail("reading MSC_CTRL");
  const auto want = static_cast<std::uint16_t>(cfg.crc ? (msc | kMscCrc) : (msc & ~kMscCrc));
  if (!adis_write_register(spi, kMscCtrl, want)) return transport_fail("writing MSC_CTRL");
  std::uint16_t back = 0;
  if (!adis_read_register(spi, kMscCtrl, &back)) return transport_fail("reading MSC_CTRL back");
  if (back != want) {
    char msg[128];
    std::snprintf(msg, sizeof msg, "MSC_CTRL reads back 0x%04X after writing 0x%04X", back, want);
    return fail(msg);
  }
  std::unique_ptr<Adis16448> d(new Adis16448(spi, time, cfg));
  d->next_poll_ = time.now();
  d->last_change_ = time.now();
  return d;
}

Adis16448::Burst Adis16448::burst(TimeNs stamp, ImuSample* out) {
  std::uint16_t tx[1 + kBurstWords] = {kBurstCommand};
  std::uint16_t rx[1 + kBurstWords] = {};
  const std::size_t n = cfg_.crc ? 1 + kBurstWords : kBurstWords;  // without CRC the burst ends at TEMP_OUT
  ++adis_.bursts;
  if (!spi_.transfer(tx, rx, n, true)) {
    ++adis_.transport_errors;
    ++stats_.dropped;
    error_.set("ADIS16448: burst read failed: %s", spi_.error());
    return Burst::kTransport;
  }
  const std::uint16_t* w = rx + 1;  // w[0] DIAG_STAT, w[1..3] gyro, w[4..6] accel, w[7..9] mag, w[10] baro, w[11] temp
  if (cfg_.crc) {
    const std::uint16_t expect = burst_crc(w + 1);
    if (w[12] != expect) {
      ++adis_.crc_errors;
      ++stats_.dropped;
      ++sequence_;
      error_.set("ADIS16448: burst CRC 0x%04X, computed 0x%04X (dropped)", w[12], expect);
      return Burst::kRejected;
    }
  }
  adis_.last_diag = w[0];
  const std::array<std::uint16_t, 7> data = {w[1], w[2], w[3], w[4], w[5], w[6], w[11]};
  const TimeNs now = time_.now();
  if (have_last_ && data == last_data_) {
    ++adis_.duplicates;
    if (!stuck_reported_ && now - last_change_ > cfg_.stuck_ns) {
      stuck_reported_ = true;
      ++adis_.stuck_reports;
      error_.set("ADIS16448: output frozen for %.0f ms (stuck sensor?)", static_cast<double>(now - last_change_) / 1e6);
    }
    return Burst::kDuplicate;  // polled before new data: not a sample, not a drop
  }
  have_last_ = true;
  last_data_ = data;
  last_change_ = now;
  stuck_reported_ = false;
  ++sequence_;
  if ((w[0] & (kDiagSpiFail | kDiagFlashFail | kDiagSelfTestFail | kDiagAxisSelfTestMask)) != 0U) {
    ++adis_.diag_errors;
    ++stats_.dropped;
    char text[192];
    error_.set("ADIS16448: DIAG_STAT 0x%04X (%s): sample dropped", w[0], describe_diag(w[0], text, sizeof text));
    return Burst::kRejected;
  }
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  constexpr double kG = 9.80665;
  out->t_ns = stamp;
  for (int i = 0; i < 3; ++i) {
    out->gyro_rad_s[i] = static_cast<std::int16_t>(w[1 + i]) * kGyroDegPerLsb * kDegToRad;
    out->accel_m_s2[i] = static_cast<std::int16_t>(w[4 + i]) * kAccelMgPerLsb * 1e-3 * kG;
  }
  out->sequence = sequence_;
  return Burst::kSample;
}

SourceStatus Adis16448::read(ImuSample* out, TimeNs timeout_ns) {
  if (fatal_) {
    ++stats_.errors;
    return SourceStatus::kError;
  }
  const TimeNs deadline = time_.now() + (timeout_ns > 0 ? timeout_ns : 0);
  for (;;) {
    TimeNs stamp = 0;
    if (cfg_.data_ready != nullptr) {
      if (!cfg_.data_ready->wait(deadline, &stamp)) return SourceStatus::kTimeout;
    } else {
      if (next_poll_ > deadline) {
        time_.sleep_until(deadline);
        return SourceStatus::kTimeout;
      }
      time_.sleep_until(next_poll_);
      stamp = time_.now();
      next_poll_ += cfg_.poll_period_ns;
      if (next_poll_ < stamp) next_poll_ = stamp + cfg_.poll_period_ns;  // overran: keep the period, skip
    }
    const Burst b = burst(stamp, out);
    if (b == Burst::kSample) {
      failures_in_row_ = 0;
      ++stats_.delivered;
      return SourceStatus::kOk;
    }
    if (b == Burst::kDuplicate) continue;
    // A CRC, DIAG_STAT or transport failure: counted already; many in a row are fatal.
    if (++failures_in_row_ >= cfg_.max_consecutive_failures) {
      fatal_ = true;
      ++stats_.errors;
      char last[256];
      std::snprintf(last, sizeof last, "%s", error_.text());
      error_.set("ADIS16448: %u consecutive failed bursts; last: %s", failures_in_row_, last);
      return SourceStatus::kError;
    }
  }
}

}  // namespace plv::drivers
