#pragma once
// The front end's orchestrator: one mono frame in, one FramePacket out. Stages: points (KLT tracks),
// lines (LSD, descriptor, matching to the previous frame), vanishing points (Manhattan triplet and
// line association). All buffers live in the object; construct it once.
#include <opencv2/core.hpp>

#include "plv/camera/camera_model.hpp"
#include "plv/frontend/line_descriptor.hpp"
#include "plv/frontend/line_detector.hpp"
#include "plv/frontend/line_matcher.hpp"
#include "plv/frontend/line_tracker.hpp"
#include "plv/frontend/packet.hpp"
#include "plv/frontend/point_tracker.hpp"
#include "plv/frontend/vanishing_points.hpp"

namespace plv::frontend {

struct FrontendConfig {
  PointTrackerConfig points;
  LineDetectorConfig lines;
  LineTrackerConfig tracks;  ///< matching gates, misses tolerated, lines output per frame
  VpConfig vps;
  int descriptor_samples = 24;  ///< samples along a segment for its descriptor
  bool enable_lines = true;
  bool enable_vps = true;
};

/// Cost of the last frame's stages [ms]: wall clock (steady_clock) and this thread's CPU time
/// (CLOCK_THREAD_CPUTIME_ID, which excludes time the thread was preempted). For benchmarks, never
/// for tests.
struct StageTimes {
  double points_ms = 0, lines_ms = 0, vps_ms = 0, total_ms = 0;
  double points_cpu_ms = 0, lines_cpu_ms = 0, vps_cpu_ms = 0, total_cpu_ms = 0;
  double lsd_cpu_ms = 0, describe_cpu_ms = 0, track_cpu_ms = 0;  ///< parts of lines_cpu_ms
};

class Frontend {
 public:
  explicit Frontend(const CameraModel& cam, const FrontendConfig& cfg = {});

  /// gray: CV_8UC1 at the camera's resolution. R_cur_prev (nullable): rotation from the previous
  /// camera frame into the current one (e.g. integrated gyro, R_C_I R_Ik_Ik-1 R_I_C); it seeds
  /// KLT, the line matcher's prediction and the VP tracking.
  void process(std::int64_t t_ns, const cv::Mat& gray, const Eigen::Matrix3d* R_cur_prev, FramePacket* out);

  const StageTimes& times() const { return times_; }
  const PointTracker& point_tracker() const { return points_; }
  int num_line_matches() const { return num_line_matches_; }
  const LineDetector& line_detector() const { return detector_; }
  const LineTracker& line_tracker() const { return lines_; }
  const CameraModel& camera() const { return cam_; }

 private:
  void track_lines(const cv::Mat& gray, const Eigen::Matrix3d* R_cur_prev, FramePacket* out);
  void find_vps(const Eigen::Matrix3d* R_cur_prev, FramePacket* out);

  CameraModel cam_;
  FrontendConfig cfg_;
  PointTracker points_;
  LineDetector detector_;
  LineTracker lines_;
  VanishingPointEstimator vp_;
  StageTimes times_;
  // This frame's described segments (scratch) and the output lines' lengths.
  std::array<Segment, kMaxLines> cur_segs_;
  std::array<LineDescriptor, kMaxLines> cur_desc_;
  std::array<Eigen::Vector2d, kMaxLines> cur_uv_s_, cur_uv_e_;
  std::array<int, kMaxLines> assoc_{};
  std::array<Eigen::Vector2d, kMaxLines> vp_s_, vp_e_;
  std::array<double, kMaxLines> vp_w_{}, out_len_{};
  int num_line_matches_ = 0;
};

}  // namespace plv::frontend
