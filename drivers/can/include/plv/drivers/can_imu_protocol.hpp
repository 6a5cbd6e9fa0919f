#pragma once
// The PLV IMU-over-CAN wire protocol (docs/drivers.md, "IMU over SocketCAN"): encoder and decoder
// as pure functions, plus the regrouping of the classic-CAN frames of one sample.
//
// Classic CAN (3 frames of 8 bytes per sample, standard 11-bit ids base+0, base+1, base+2):
//   base+0 GYRO : [0] seq (u8) | [1..6] gyro x,y,z  int16 LE, 1/2048 rad/s per LSB | [7] 0
//   base+1 ACCEL: [0] seq (u8) | [1..6] accel x,y,z int16 LE, 1/512 m/s^2 per LSB  | [7] 0
//   base+2 TIME : [0] seq (u8) | [1..4] device time u32 LE [us, wraps] | [5] flags | [6] version 1 | [7] 0
// CAN FD (1 frame of 32 bytes, standard id base+8):
//   [0] version 1 | [1] flags | [2..3] seq u16 LE | [4..7] device time u32 LE [us]
//   [8..19] gyro x,y,z float32 LE [rad/s] | [20..31] accel x,y,z float32 LE [m/s^2]
// Flags: bit 0 saturated (a value was clipped), bit 1 device fault. Flagged samples are not valid.
#include <array>
#include <cstddef>
#include <cstdint>

namespace plv::drivers::canimu {

inline constexpr std::uint32_t kDefaultBaseId = 0x100;
inline constexpr std::uint32_t kGyroOffset = 0;
inline constexpr std::uint32_t kAccelOffset = 1;
inline constexpr std::uint32_t kTimeOffset = 2;
inline constexpr std::uint32_t kFdOffset = 8;
inline constexpr std::uint8_t kVersion = 1;
inline constexpr double kGyroLsbRadS = 1.0 / 2048.0;
inline constexpr double kAccelLsbMs2 = 1.0 / 512.0;
inline constexpr std::size_t kClassicLen = 8;
inline constexpr std::size_t kFdLen = 32;
inline constexpr std::uint8_t kFlagSaturated = 0x01;
inline constexpr std::uint8_t kFlagDeviceFault = 0x02;

// can_id flag bits, as in <linux/can.h> (kept here so the protocol has no OS dependency).
inline constexpr std::uint32_t kIdExtendedFlag = 0x80000000U;
inline constexpr std::uint32_t kIdRemoteFlag = 0x40000000U;
inline constexpr std::uint32_t kIdErrorFlag = 0x20000000U;
inline constexpr std::uint32_t kStandardIdMask = 0x7FFU;

/// One CAN or CAN FD frame, can_id encoded as the kernel does (flags in the top bits).
struct Frame {
  std::uint32_t can_id = 0;
  std::uint8_t len = 0;  ///< payload bytes
  bool fd = false;       ///< a CAN FD frame
  std::array<std::uint8_t, 64> data{};
};

/// One IMU sample as carried on the bus, in SI units.
struct WireSample {
  std::uint16_t seq = 0;             ///< classic: only the low 8 bits travel
  std::uint32_t device_time_us = 0;  ///< the device's wrapping microsecond counter
  std::uint8_t flags = 0;
  std::array<double, 3> gyro_rad_s{};
  std::array<double, 3> accel_m_s2{};
};

/// Classic encoding: three frames GYRO, ACCEL, TIME. Values beyond the int16 range are clipped and the
/// saturated flag set in the TIME frame (returned flags include it). base_id must be <= 0x7FD.
std::uint8_t encode_classic(const WireSample& s, std::uint32_t base_id, std::array<Frame, 3>* out);
/// CAN FD encoding: one 32-byte frame. Non-finite values are sent as they are (the decoder rejects them).
void encode_fd(const WireSample& s, std::uint32_t base_id, Frame* out);

enum class PartKind : std::uint8_t {
  kGyro,
  kAccel,
  kTime,
  kFdSample,     ///< a complete sample (CAN FD)
  kUnknownId,    ///< not one of the protocol's ids (or an extended id)
  kWrongLength,  ///< a protocol id with the wrong length or frame type
  kBadVersion,   ///< version byte or reserved bytes not as specified
  kNonFinite,    ///< an FD sample with NaN / Inf
  kRemote,       ///< a remote-transmission request
  kErrorFrame,   ///< a controller error frame (CAN_ERR_FLAG); error_class holds can_id's class bits
};

struct Part {
  PartKind kind = PartKind::kUnknownId;
  std::uint8_t seq8 = 0;              ///< classic parts
  std::array<std::int16_t, 3> raw{};  ///< classic GYRO / ACCEL counts
  std::uint32_t device_time_us = 0;   ///< classic TIME
  std::uint8_t flags = 0;             ///< classic TIME
  WireSample fd{};                    ///< kFdSample
  std::uint32_t error_class = 0;      ///< kErrorFrame
};

/// Decodes one frame; never fails on any input (every malformed frame is a named PartKind).
Part decode(const Frame& f, std::uint32_t base_id);
/// Short name of a part kind for messages.
const char* part_kind_name(PartKind k);

/// A complete classic sample regrouped from its three frames.
struct Group {
  std::uint8_t seq8 = 0;
  WireSample sample{};
};

/// Regroups GYRO / ACCEL / TIME frames by sequence counter. Frames of one sample may come in any
/// order; a frame with a different counter (or a repeated part) closes the pending group, which is
/// then counted as incomplete and discarded.
class GroupAssembler {
 public:
  /// Feed a classic part (kGyro / kAccel / kTime; others are ignored). Returns true and fills *out when
  /// the part completes a group.
  bool feed(const Part& p, Group* out);
  std::uint64_t incomplete_groups() const { return incomplete_; }
  void reset() { mask_ = 0; }

 private:
  std::uint8_t mask_ = 0;
  std::uint8_t seq_ = 0;
  Group pending_{};
  std::uint64_t incomplete_ = 0;
};

}  // namespace plv::drivers::canimu
