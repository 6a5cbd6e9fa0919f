#pragma once
// A timestamped pose trajectory (IMU frame I in a world frame W) and its association with a ground
// truth by time.
#include <string>
#include <vector>

#include "plv/estimator/types.hpp"

namespace plv::eval {

/// Pose of I in W at t_ns: x_W = R_W_I x_I + p_I_in_W.
struct StampedPose {
  TimeNs t_ns = 0;
  Mat3 R_W_I = Mat3::Identity();
  Vec3 p_I_in_W = Vec3::Zero();
};

using Trajectory = std::vector<StampedPose>;

/// Ground-truth pose at time t by linear interpolation of position and slerp of rotation between
/// the two samples around t. Requires gt sorted by time. False if t is outside the ground truth or
/// the bracketing samples are more than max_gap_ns apart.
bool interpolate(const Trajectory& gt, TimeNs t_ns, TimeNs max_gap_ns, StampedPose& out);

/// Pairs (estimate, ground truth at the estimate's time) for every estimate the ground truth covers.
struct Association {
  Trajectory est;   ///< the estimates that were associated, in time order
  Trajectory gt;    ///< ground truth at the same times
  int dropped = 0;  ///< estimates outside the ground truth or over a gap
};
Association associate(const Trajectory& est, const Trajectory& gt, TimeNs max_gap_ns);

/// True if strictly increasing in time; otherwise `why` names the first offending index.
bool is_time_ordered(const Trajectory& t, std::string* why = nullptr);

}  // namespace plv::eval
