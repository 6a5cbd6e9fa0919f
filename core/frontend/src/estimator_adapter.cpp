#include "plv/frontend/estimator_adapter.hpp"

#include <algorithm>
#include <cmath>

namespace plv::frontend {

plv::ImuSample to_estimator(const plv::platform::ImuSample& s) {
  plv::ImuSample o;
  o.t_ns = s.t_ns;
  o.gyro_rad_s = Vec3(s.gyro_rad_s[0], s.gyro_rad_s[1], s.gyro_rad_s[2]);
  o.accel_m_s2 = Vec3(s.accel_m_s2[0], s.accel_m_s2[1], s.accel_m_s2[2]);
  return o;
}

int to_point_observations(const FramePacket& pkt, PointObservation* out, int capacity) {
  const int n = std::min(pkt.num_points, capacity);
  for (int i = 0; i < n; ++i) {
    out[i].track_id = pkt.points[i].track_id;
    out[i].uv = pkt.points[i].uv;
  }
  return n;
}

int to_line_observations(const FramePacket& pkt, LineObservation* out, int capacity, double max_vp_uv) {
  const int n = std::min(pkt.num_lines, capacity);
  for (int i = 0; i < n; ++i) {
    const LineFeature& l = pkt.lines[i];
    LineObservation& o = out[i];
    o.track_id = l.track_id;
    o.uv_s = l.uv_s;
    o.uv_e = l.uv_e;
    o.has_vp = false;
    o.vp_uv.setZero();
    o.vp_sigma = 0.0;
    if (l.vp < 0 || l.vp >= pkt.num_vps) continue;
    const VanishingPoint& vp = pkt.vps[l.vp];
    const Eigen::Vector3d& d = vp.dir_C;
    if (std::abs(d.z()) < 1e-9) continue;
    const Eigen::Vector2d uv(d.x() / d.z(), d.y() / d.z());
    if (!uv.allFinite() || uv.cwiseAbs().maxCoeff() > max_vp_uv) continue;
    o.has_vp = true;
    o.vp_uv = uv;
    o.vp_sigma = vp.sigma_rad * (1.0 + uv.squaredNorm());
  }
  return n;
}

}  // namespace plv::frontend
