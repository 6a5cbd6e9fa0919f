#include "plv/eval/trajectory.hpp"

#include <algorithm>

namespace plv::eval {

bool interpolate(const Trajectory& gt, TimeNs t_ns, TimeNs max_gap_ns, StampedPose& out) {
  if (gt.empty() || t_ns < gt.front().t_ns || t_ns > gt.back().t_ns) return false;
  const auto it =
      std::lower_bound(gt.begin(), gt.end(), t_ns, [](const StampedPose& p, TimeNs t) { return p.t_ns < t; });
  if (it->t_ns == t_ns) {
    out = *it;
    return true;
  }
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  if (b.t_ns - a.t_ns > max_gap_ns) return false;
  const double s = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  out.t_ns = t_ns;
  out.p_I_in_W = (1.0 - s) * a.p_I_in_W + s * b.p_I_in_W;
  out.R_W_I = Quat(a.R_W_I).slerp(s, Quat(b.R_W_I)).normalized().toRotationMatrix();
  return true;
}

Association associate(const Trajectory& est, const Trajectory& gt, TimeNs max_gap_ns) {
  Association a;
  a.est.reserve(est.size());
  a.gt.reserve(est.size());
  for (const StampedPose& e : est) {
    StampedPose g;
    if (interpolate(gt, e.t_ns, max_gap_ns, g)) {
      a.est.push_back(e);
      a.gt.push_back(g);
    } else {
      ++a.dropped;
    }
  }
  return a;
}

bool is_time_ordered(const Trajectory& t, std::string* why) {
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i].t_ns <= t[i - 1].t_ns) {
      if (why != nullptr) *why = "pose " + std::to_string(i) + " is not later than pose " + std::to_string(i - 1);
      return false;
    }
  }
  return true;
}

}  // namespace plv::eval
