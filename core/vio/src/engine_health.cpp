#include "plv/vio/engine_health.hpp"

#include <algorithm>
#include <cinttypes>

#include "plv/estimator/line_triangulation.hpp"
#include "plv/health/finding.hpp"

namespace plv::vio {

using plv::health::Code;
using plv::health::Severity;

namespace {

plv::health::ImageCheckConfig image_config(const plv::CameraModel& cam) {
  plv::health::ImageCheckConfig c;
  c.expected_width = cam.width;
  c.expected_height = cam.height;
  return c;
}

}  // namespace

FrontendHealth::FrontendHealth(const plv::CameraModel& cam)
    : reg_(std::make_unique<plv::health::Registry>()), images_(image_config(cam), reg_.get(), "camera") {}

bool FrontendHealth::check_frame(std::int64_t t_ns, const std::uint8_t* pixels, std::uint32_t width,
                                 std::uint32_t height, std::uint32_t stride, plv::frontend::ImageFlags* flags) {
  plv::health::ImageView v;
  v.data = pixels;
  // Sizes beyond int are not images any camera delivers: clamp to -1 so the monitor refuses them.
  v.width = width > 1u << 30 ? -1 : static_cast<int>(width);
  v.height = height > 1u << 30 ? -1 : static_cast<int>(height);
  v.stride_bytes = static_cast<std::ptrdiff_t>(stride);
  v.bytes_per_pixel = 1;
  const plv::health::ImageStatus st = images_.feed(v, t_ns, frames_++);
  flags->usable = st.usable;
  flags->frozen = st.frozen;
  flags->black = st.black;
  flags->saturated = st.saturated;
  have_frame_ = true;
  return st.usable;
}

void FrontendHealth::note_imu_forgotten(std::uint64_t forgotten_total, std::int64_t t_ns) {
  if (!have_frame_) {
    forgotten_seen_ = forgotten_total;
    return;
  }
  if (forgotten_total <= forgotten_seen_) return;
  const std::uint64_t n = forgotten_total - forgotten_seen_;
  forgotten_seen_ = forgotten_total;
  reg_->record(Code::kImuBufferOverflow, Severity::kWarning, "front-end IMU buffer", t_ns,
               "%" PRIu64
               " IMU samples forgotten before the frame at t = %.6f s: more samples between two frames "
               "than the front end's buffer holds (the gyro prior of this frame misses them)",
               n, ns_to_s(t_ns));
}

int contradicting_tracks(const FilterStats& stats, std::array<std::uint64_t, 8>* seen_points,
                         std::array<std::uint64_t, 8>* seen_lines) {
  std::uint64_t n = 0;
  for (const TriangulationStatus r :
       {TriangulationStatus::kBehindCamera, TriangulationStatus::kOutOfRange, TriangulationStatus::kLargeResidual}) {
    const auto i = static_cast<std::size_t>(r);
    n += stats.tracks_geometry[i] - (*seen_points)[i];
  }
  for (const LineTriangulationStatus r : {LineTriangulationStatus::kBehindCamera, LineTriangulationStatus::kOutOfRange,
                                          LineTriangulationStatus::kLargeResidual}) {
    const auto i = static_cast<std::size_t>(r);
    n += stats.lines_geometry[i] - (*seen_lines)[i];
  }
  *seen_points = stats.tracks_geometry;
  *seen_lines = stats.lines_geometry;
  return static_cast<int>(std::min<std::uint64_t>(n, 1U << 30));
}

plv::health::FrameHealthInput frame_health_input(std::int64_t t_ns, const FrameReport& rep, const FrameFacts& facts,
                                                 const ImuState& x, const Mat<15, 15>& P_imu) {
  plv::health::FrameHealthInput in;
  in.t_ns = t_ns;
  in.vision_update = rep.updated;
  in.zupt_update = facts.zupt_applied;
  in.tracks_tested = rep.tracks_used + rep.tracks_chi2 + rep.lines_used + rep.lines_chi2 + facts.tracks_contradicting;
  in.tracks_rejected = rep.tracks_chi2 + rep.lines_chi2 + facts.tracks_contradicting;
  in.nis_accepted = 0.0;
  in.dof_accepted = 0;
  in.v_I_in_G = x.v_I_in_G;
  in.has_accel = false;
  plv::health::set_covariance(P_imu, in);
  in.imu_only = facts.imu_only;
  in.camera_frozen = facts.camera_frozen;
  in.gap_bridged = facts.gap_bridged;
  return in;
}

EstimatorHealth::EstimatorHealth(const plv::health::HealthConfig& cfg, std::size_t max_frames)
    : reg_(std::make_unique<plv::health::Registry>()), monitor_(cfg, reg_.get()) {
  poses_.reserve(max_frames);
}

plv::health::HealthStatus EstimatorHealth::on_filter_pose(const plv::health::FrameHealthInput& in, bool keep) {
  const plv::health::HealthStatus st = monitor_.update(in);
  if (keep) record(PoseHealth{in.t_ns, st.state, st.reason, st.reasons});
  return st;
}

void EstimatorHealth::on_held_pose(std::int64_t t_ns) { record(PoseHealth{t_ns, plv::health::HealthState::kOk}); }

void EstimatorHealth::note_imu_forgotten(const char* what, std::uint64_t forgotten_total, std::uint64_t* seen,
                                         std::int64_t t_ns) {
  if (forgotten_total <= *seen) return;
  const std::uint64_t n = forgotten_total - *seen;
  *seen = forgotten_total;
  reg_->record(Code::kImuBufferOverflow, Severity::kWarning, what, t_ns,
               "%" PRIu64
               " IMU samples forgotten by t = %.6f s: more samples between two frames than the buffer "
               "holds (the oldest were dropped)",
               n, ns_to_s(t_ns));
}

void EstimatorHealth::record(const PoseHealth& p) {
  // Beyond max_frames the poses are not recorded either (EngineCounters::poses_not_recorded).
  if (poses_.size() < poses_.capacity()) poses_.push_back(p);
}

}  // namespace plv::vio
