#include "plv/drivers/can_imu_protocol.hpp"

#include <cmath>
#include <cstring>

namespace plv::drivers::canimu {

namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFU);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFU);
}
std::uint16_t get_u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
void put_f32(std::uint8_t* p, double v) {
  const auto f = static_cast<float>(v);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  put_u32(p, bits);
}
double get_f32(const std::uint8_t* p) {
  const std::uint32_t bits = get_u32(p);
  float f = 0.0F;
  std::memcpy(&f, &bits, sizeof f);
  return static_cast<double>(f);
}

// Quantise v / lsb to int16, clipping at +-32767; sets *clipped when it had to (or v is not finite).
std::int16_t quantise(double v, double lsb, bool* clipped) {
  const double q = std::round(v / lsb);
  if (!(q >= -32767.0 && q <= 32767.0)) {  // also catches NaN
    *clipped = true;
    if (std::isnan(q)) return 0;
    return q > 0 ? std::int16_t{32767} : std::int16_t{-32767};
  }
  return static_cast<std::int16_t>(q);
}

void encode_vec(const std::array<double, 3>& v, double lsb, std::uint8_t seq, std::uint32_t id, Frame* f,
                bool* clipped) {
  *f = Frame{};
  f->can_id = id;
  f->len = kClassicLen;
  f->data[0] = seq;
  for (int i = 0; i < 3; ++i) {
    put_u16(&f->data[1 + 2 * i], static_cast<std::uint16_t>(quantise(v[i], lsb, clipped)));
  }
}

}  // namespace

std::uint8_t encode_classic(const WireSample& s, std::uint32_t base_id, std::array<Frame, 3>* out) {
  const auto seq = static_cast<std::uint8_t>(s.seq & 0xFFU);
  bool clipped = false;
  encode_vec(s.gyro_rad_s, kGyroLsbRadS, seq, (base_id + kGyroOffset) & kStandardIdMask, &(*out)[0], &clipped);
  encode_vec(s.accel_m_s2, kAccelLsbMs2, seq, (base_id + kAccelOffset) & kStandardIdMask, &(*out)[1], &clipped);
  Frame& t = (*out)[2];
  t = Frame{};
  t.can_id = (base_id + kTimeOffset) & kStandardIdMask;
  t.len = kClassicLen;
  t.data[0] = seq;
  put_u32(&t.data[1], s.device_time_us);
  const auto flags = static_cast<std::uint8_t>(s.flags | (clipped ? kFlagSaturated : 0U));
  t.data[5] = flags;
  t.data[6] = kVersion;
  return flags;
}

void encode_fd(const WireSample& s, std::uint32_t base_id, Frame* out) {
  *out = Frame{};
  out->can_id = (base_id + kFdOffset) & kStandardIdMask;
  out->len = kFdLen;
  out->fd = true;
  out->data[0] = kVersion;
  out->data[1] = s.flags;
  put_u16(&out->data[2], s.seq);
  put_u32(&out->data[4], s.device_time_us);
  for (int i = 0; i < 3; ++i) {
    put_f32(&out->data[8 + 4 * i], s.gyro_rad_s[i]);
    put_f32(&out->data[20 + 4 * i], s.accel_m_s2[i]);
  }
}

Part decode(const Frame& f, std::uint32_t base_id) {
  Part p;
  if ((f.can_id & kIdErrorFlag) != 0U) {
    p.kind = PartKind::kErrorFrame;
    p.error_class = f.can_id & 0x1FFFFFFFU;
    return p;
  }
  if ((f.can_id & kIdExtendedFlag) != 0U) return p;  // kUnknownId: the protocol uses standard ids only
  const std::uint32_t id = f.can_id & kStandardIdMask;
  const std::uint32_t base = base_id & kStandardIdMask;
  const std::uint32_t off = (id - base) & kStandardIdMask;
  if (off != kGyroOffset && off != kAccelOffset && off != kTimeOffset && off != kFdOffset) return p;
  if ((f.can_id & kIdRemoteFlag) != 0U) {
    p.kind = PartKind::kRemote;
    return p;
  }
  const std::size_t len = f.len;
  if (off == kFdOffset) {
    if (!f.fd || len != kFdLen) {
      p.kind = PartKind::kWrongLength;
      return p;
    }
    if (f.data[0] != kVersion) {
      p.kind = PartKind::kBadVersion;
      return p;
    }
    WireSample& s = p.fd;
    s.flags = f.data[1];
    s.seq = get_u16(&f.data[2]);
    s.device_time_us = get_u32(&f.data[4]);
    bool finite = true;
    for (int i = 0; i < 3; ++i) {
      s.gyro_rad_s[i] = get_f32(&f.data[8 + 4 * i]);
      s.accel_m_s2[i] = get_f32(&f.data[20 + 4 * i]);
      finite = finite && std::isfinite(s.gyro_rad_s[i]) && std::isfinite(s.accel_m_s2[i]);
    }
    p.kind = finite ? PartKind::kFdSample : PartKind::kNonFinite;
    return p;
  }
  if (f.fd || len != kClassicLen) {
    p.kind = PartKind::kWrongLength;
    return p;
  }
  p.seq8 = f.data[0];
  if (off == kTimeOffset) {
    if (f.data[6] != kVersion || f.data[7] != 0) {
      p.kind = PartKind::kBadVersion;
      return p;
    }
    p.device_time_us = get_u32(&f.data[1]);
    p.flags = f.data[5];
    p.kind = PartKind::kTime;
    return p;
  }
  if (f.data[7] != 0) {
    p.kind = PartKind::kBadVersion;
    return p;
  }
  for (int i = 0; i < 3; ++i) p.raw[i] = static_cast<std::int16_t>(get_u16(&f.data[1 + 2 * i]));
  p.kind = off == kGyroOffset ? PartKind::kGyro : PartKind::kAccel;
  return p;
}

const char* part_kind_name(PartKind k) {
  switch (k) {
    case PartKind::kGyro: return "gyro frame";
    case PartKind::kAccel: return "accel frame";
    case PartKind::kTime: return "time frame";
    case PartKind::kFdSample: return "CAN FD sample";
    case PartKind::kUnknownId: return "unknown id";
    case PartKind::kWrongLength: return "wrong length or frame type";
    case PartKind::kBadVersion: return "bad version or reserved byte";
    case PartKind::kNonFinite: return "non-finite value";
    case PartKind::kRemote: return "remote frame";
    case PartKind::kErrorFrame: return "error frame";
  }
  return "?";
}

bool GroupAssembler::feed(const Part& p, Group* out) {
  std::uint8_t bit = 0;
  switch (p.kind) {
    case PartKind::kGyro: bit = 1; break;
    case PartKind::kAccel: bit = 2; break;
    case PartKind::kTime: bit = 4; break;
    default: return false;
  }
  if (mask_ != 0 && (p.seq8 != seq_ || (mask_ & bit) != 0)) {
    ++incomplete_;
    mask_ = 0;
  }
  if (mask_ == 0) {
    pending_ = Group{};
    seq_ = p.seq8;
    pending_.seq8 = p.seq8;
  }
  mask_ = static_cast<std::uint8_t>(mask_ | bit);
  WireSample& s = pending_.sample;
  s.seq = p.seq8;
  if (bit == 1) {
    for (int i = 0; i < 3; ++i) s.gyro_rad_s[i] = p.raw[i] * kGyroLsbRadS;
  } else if (bit == 2) {
    for (int i = 0; i < 3; ++i) s.accel_m_s2[i] = p.raw[i] * kAccelLsbMs2;
  } else {
    s.device_time_us = p.device_time_us;
    s.flags = p.flags;
  }
  if (mask_ != 7) return false;
  mask_ = 0;
  *out = pending_;
  return true;
}

}  // namespace plv::drivers::canimu
