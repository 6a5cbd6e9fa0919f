#include "adis16448_model.hpp"

#include <cmath>

namespace plv::test {

using namespace drivers::adis16448;

void Adis16448Model::reset_registers() {
  regs_.fill(0);
  regs_[kMscCtrl >> 1U] = 0x0006;  // data ready enabled on DIO1, active high (power-on default)
  regs_[kSmplPrd >> 1U] = 0x0001;
  regs_[kProdId >> 1U] = faults.prod_id;
  self_test_running_ = false;
}

std::int64_t Adis16448Model::sample_index(TimeNs t) const {
  return static_cast<std::int64_t>(std::floor(static_cast<double>(t) * kInternalRateHz / 1e9));
}

std::array<std::int16_t, 6> Adis16448Model::raw_sample(std::int64_t k) const {
  // A slow rotation about x plus a deterministic +-3 LSB dither, gravity on z (1 g = 1200.5 LSB).
  std::array<std::int16_t, 6> r{};
  const auto dither = [k](int axis) {
    const std::uint64_t h =
        (static_cast<std::uint64_t>(k) * 6364136223846793005ULL + 1442695040888963407ULL * (axis + 1));
    return static_cast<int>((h >> 33U) % 7U) - 3;
  };
  r[0] = static_cast<std::int16_t>(std::lround(250.0 * std::sin(static_cast<double>(k) * 0.01)) + dither(0));
  r[1] = static_cast<std::int16_t>(25 + dither(1));  // 1 deg/s
  r[2] = static_cast<std::int16_t>(-12 + dither(2));
  r[3] = static_cast<std::int16_t>(dither(3));
  r[4] = static_cast<std::int16_t>(dither(4));
  r[5] = static_cast<std::int16_t>(1200 + dither(5));
  return r;
}

void Adis16448Model::update_self_test() {
  if (self_test_running_ && !faults.self_test_hangs && time_.now() >= self_test_until_) {
    self_test_running_ = false;
    regs_[kMscCtrl >> 1U] = static_cast<std::uint16_t>(regs_[kMscCtrl >> 1U] & ~kMscSelfTest);
    regs_[kDiagStat >> 1U] = faults.self_test_result;
  }
}

std::uint16_t Adis16448Model::read_reg(std::uint8_t addr) {
  update_self_test();
  return regs_[(addr & 0x7FU) >> 1U];
}

void Adis16448Model::write_byte(std::uint8_t addr, std::uint8_t value) {
  const std::size_t i = (addr & 0x7FU) >> 1U;
  if (addr == kGlobCmd && (value & kGlobReset) != 0U) {
    ++resets;
    reset_registers();
    busy_until_ = time_.now() + 90 * plv::kNsPerMs;
    return;
  }
  if (i == (kProdId >> 1U) || i == (kDiagStat >> 1U)) return;  // read-only
  std::uint16_t v = regs_[i];
  if ((addr & 1U) == 0U) {
    v = static_cast<std::uint16_t>((v & 0xFF00U) | value);
  } else {
    v = static_cast<std::uint16_t>((v & 0x00FFU) | (value << 8U));
  }
  regs_[i] = v;
  if (i == (kMscCtrl >> 1U) && (v & kMscSelfTest) != 0U && !self_test_running_) {
    self_test_running_ = true;
    self_test_until_ = time_.now() + 45 * plv::kNsPerMs;
  }
}

bool Adis16448Model::transfer(const std::uint16_t* tx, std::uint16_t* rx, std::size_t n, bool burst) {
  ++transfers_;
  time_.t += static_cast<plv::TimeNs>(n) * (burst ? 16'000 : 25'000);  // 16 bits at 1 MHz (+ 9 us stall)
  if (faults.spi_fail_every != 0 && transfers_ % faults.spi_fail_every == 0) return false;
  if (faults.silent || time_.now() < busy_until_) {
    for (std::size_t i = 0; i < n; ++i) rx[i] = 0;
    return true;
  }
  if (burst && n >= 1 && tx[0] == kBurstCommand) {
    ++bursts;
    rx[0] = have_pending_ ? read_reg(pending_addr_) : 0;
    have_pending_ = false;
    std::int64_t k = sample_index(time_.now());
    if (faults.stuck) {
      if (stuck_k_ < 0) stuck_k_ = k;
      k = stuck_k_;
    }
    const auto raw = raw_sample(k);
    std::uint16_t out[13] = {};
    out[0] = faults.burst_diag;
    for (int i = 0; i < 6; ++i) out[1 + i] = static_cast<std::uint16_t>(raw[i]);
    out[7] = 100;
    out[8] = 200;
    out[9] = 300;                                            // magnetometer
    out[10] = 50000;                                         // BARO_OUT
    out[11] = static_cast<std::uint16_t>(0x0010 + (k % 2));  // TEMP_OUT
    out[12] = burst_crc(out + 1);
    if (faults.crc_error_every != 0 && bursts % faults.crc_error_every == 0) out[12] ^= 0x0100;
    const bool crc_on = (regs_[kMscCtrl >> 1U] & kMscCrc) != 0U;
    const std::size_t words = crc_on ? 13 : 12;
    for (std::size_t i = 1; i < n; ++i) rx[i] = i - 1 < words ? out[i - 1] : 0;
    return true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    rx[i] = have_pending_ ? read_reg(pending_addr_) : 0;
    have_pending_ = false;
    const std::uint16_t w = tx[i];
    const auto addr = static_cast<std::uint8_t>((w >> 8U) & 0x7FU);
    if ((w & 0x8000U) != 0U) {
      write_byte(addr, static_cast<std::uint8_t>(w & 0xFFU));
    } else {
      have_pending_ = true;
      pending_addr_ = addr;
    }
  }
  return true;
}

}  // namespace plv::test
