#pragma once
// Whether an accuracy figure (ATE RMSE) describes a run (docs/replay.md "Accuracy figures"): it is
// printed with the number of poses it covers, and flagged when it covers too little of the run.
//
// - At least kMinAccuracyPoses poses: with independent errors the RMSE of N poses has a relative
//   standard error of about 1/sqrt(2N) (10 % at N = 50), and the SE3 alignment fits 6 parameters to the
//   3N coordinates, which understates the RMSE by sqrt(1 - 2/N) (2 % at N = 50; 5 poses: 22 %).
// - At least kMinAccuracyFraction of the run's frames: VIO errors are not independent but grow with
//   time (drift), so a figure over the first tenth of a run says how it started, not how it went.
#include <cstddef>

namespace plv::replay {

inline constexpr std::size_t kMinAccuracyPoses = 50;
inline constexpr double kMinAccuracyFraction = 0.5;

/// poses: poses the figure is computed over; frames: frames of the run (delivered by the camera).
inline bool accuracy_meaningful(std::size_t poses, std::size_t frames) {
  return poses >= kMinAccuracyPoses && static_cast<double>(poses) >= kMinAccuracyFraction * static_cast<double>(frames);
}

}  // namespace plv::replay
