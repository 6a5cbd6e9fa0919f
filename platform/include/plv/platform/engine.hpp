#pragma once
// What the runtime drives (docs/platform.md): a VIO engine split into its front-end half (runs on the
// front-end thread) and its estimator half (runs on the estimator thread). The same engine runs under
// the threaded pipeline (pipeline.hpp) and the single-threaded replay (run_sequential), and both call it
// in the same order with the same data, so their outputs are identical to the bit.
//
// Packet is the front end's measurement packet; it must have a member `t_ns` (the frame's stamp).
#include <array>
#include <cstddef>
#include <cstdint>

#include "plv/platform/clock.hpp"
#include "plv/platform/sensor_source.hpp"

namespace plv::platform {

/// A published pose: IMU frame I in the global frame G at t_ns.
struct PoseStamped {
  TimeNs t_ns = 0;
  std::array<double, 3> p_I_in_G{};
  std::array<double, 4> q_G_I_xyzw{0.0, 0.0, 0.0, 1.0};
  std::uint64_t frames = 0;  ///< filter updates behind this pose
  /// The engine's health verdict on the estimate this pose is predicted from (its newest frame's), in
  /// the engine's own codes: the platform carries them and does not interpret them. plv::vio's engine
  /// writes plv::health::HealthState (0 ok, 1 degraded, 2 lost), the state's first HealthReason
  /// (HealthReason::kCount when ok) and the bit mask of all its reasons (plv::health::bit) -- a
  /// plv::health::PoseHealth; plv_live's pose stream writes them (docs/drivers.md, "plv_live").
  std::uint8_t health = 0;
  std::uint8_t health_reason = 0;
  std::uint32_t health_reasons = 0;
};

template <typename Packet>
class Engine {
 public:
  virtual ~Engine() = default;

  // ---- front-end thread ----
  /// Every IMU sample, in order. Before frame k the front end has received exactly the samples with
  /// t < t_k and the first sample with t >= t_k (ImuQueue::deliver_through), nothing later.
  virtual void frontend_imu(const ImuSample& s) = 0;
  /// Measures one frame into *out (out->t_ns must be meta.t_ns). Always fills a packet, possibly
  /// empty, so that every frame the front end took reaches the estimator.
  virtual void frontend_frame(const ImageMeta& meta, const std::uint8_t* pixels, Packet* out) = 0;

  // ---- estimator thread ----
  /// Every IMU sample, in order, with the same rule relative to estimator_frame as for the front end.
  virtual void estimator_imu(const ImuSample& s) = 0;
  virtual void estimator_frame(const Packet& p) = 0;
  /// The current pose, predicted through the samples newer[0..n) that estimator_imu has not seen yet
  /// (mean propagation only; must not change the estimator). false if there is no estimate yet.
  virtual bool predict(const ImuSample* newer, std::size_t n, PoseStamped* out) = 0;
};

}  // namespace plv::platform
