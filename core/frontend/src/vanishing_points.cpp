#include "plv/frontend/vanishing_points.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include "plv/estimator/types.hpp"

namespace plv::frontend {
namespace {

// Two unit vectors completing v to an orthonormal basis.
void basis_of(const Eigen::Vector3d& v, Eigen::Vector3d* b1, Eigen::Vector3d* b2) {
  const Eigen::Vector3d a = std::abs(v.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *b1 = v.cross(a).normalized();
  *b2 = v.cross(*b1);
}

}  // namespace

double vp_line_residual_sin(const Eigen::Vector3d& normal, const Eigen::Vector3d& mid, const Eigen::Vector3d& d) {
  const Eigen::Vector3d q = mid.cross(d);
  const double qn = q.norm();
  if (qn < 1e-6) return 1.0;
  return normal.cross(q / qn).norm();
}

namespace {
// The same test without square roots: n and q = m x d are both orthogonal to m, so
// cos(angle) = n . q / |q| = d . (n x m) / |m x d|, and |m x d|^2 = 1 - (m . d)^2 for unit m, d.
// Returns sin^2 of the residual (1 when d is the midpoint itself).
inline double residual_sin2(const Eigen::Vector3d& t, const Eigen::Vector3d& m, const Eigen::Vector3d& d) {
  const double md = m.dot(d);
  const double q2 = 1.0 - md * md;
  if (q2 < 1e-12) return 1.0;
  const double c = d.dot(t);
  return std::max(0.0, 1.0 - c * c / q2);
}
}  // namespace

VanishingPointEstimator::VanishingPointEstimator(const VpConfig& cfg) : cfg_(cfg), rng_(cfg.seed | 1ULL) {
  sin_thr_ = std::sin(cfg_.inlier_angle_deg * kPi / 180.0);
  sin2_thr_ = sin_thr_ * sin_thr_;
  const double r0 = std::sin(cfg_.inlier_angle_deg * kPi / 180.0 / 3.0);
  robust2_ = r0 * r0;
  prev_.setIdentity();
}

std::uint64_t VanishingPointEstimator::next_random() {
  rng_ ^= rng_ << 13;
  rng_ ^= rng_ >> 7;
  rng_ ^= rng_ << 17;
  return rng_;
}

double VanishingPointEstimator::score(const Eigen::Matrix3d& V, int n) const {
  double s = 0.0;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < 3; ++j) {
      if (residual_sin2(tang_[k], mid_[k], V.col(j)) < sin2_thr_) {
        s += w_[k];
        break;
      }
    }
  }
  return s;
}

int VanishingPointEstimator::estimate(const Eigen::Vector2d* uv_s, const Eigen::Vector2d* uv_e, const double* weight,
                                      int n_in, const Eigen::Matrix3d* R_cur_prev, VpResult* out, int* assoc) {
  out->num_vps = 0;
  int n = 0;
  std::array<int, kMaxLines> src{};  // input index of each usable line
  for (int i = 0; i < std::min(n_in, kMaxLines); ++i) {
    assoc[i] = -1;
    const Eigen::Vector3d a = uv_s[i].homogeneous(), b = uv_e[i].homogeneous();
    const Eigen::Vector3d nn = a.cross(b);
    if (!nn.allFinite() || nn.norm() < 1e-9 || !(weight[i] > 0.0)) continue;
    normal_[n] = nn.normalized();
    mid_[n] = (a.normalized() + b.normalized()).normalized();
    tang_[n] = normal_[n].cross(mid_[n]);  // unit: the normal is orthogonal to the midpoint ray
    w_[n] = weight[i];
    src[n] = i;
    ++n;
  }
  if (n < 2 * cfg_.min_lines_per_vp) {
    has_prev_ = false;
    return 0;
  }

  // Hypotheses: the previous triplet carried into this frame, then two-line samples.
  Eigen::Matrix3d best = Eigen::Matrix3d::Identity();
  double best_score = -1.0;
  bool have_carried = false;
  if (has_prev_) {
    have_carried = true;
    const Eigen::Matrix3d P = R_cur_prev ? Eigen::Matrix3d(*R_cur_prev * prev_) : prev_;
    best = P;
    best_score = score(P, n);
  }
  const int nb = std::clamp(cfg_.histogram_bins, 8, 360);
  std::array<double, 360> hist{};
  for (int h = 0; h < cfg_.hypotheses; ++h) {
    const int i = static_cast<int>(next_random() % static_cast<std::uint64_t>(n));
    int j = static_cast<int>(next_random() % static_cast<std::uint64_t>(n - 1));
    if (j >= i) ++j;
    Eigen::Vector3d v1 = normal_[i].cross(normal_[j]);
    if (v1.norm() < 1e-6) continue;
    v1.normalize();
    Eigen::Vector3d b1, b2;
    basis_of(v1, &b1, &b2);
    std::fill(hist.begin(), hist.begin() + nb, 0.0);
    for (int k = 0; k < n; ++k) {
      if (residual_sin2(tang_[k], mid_[k], v1) < sin2_thr_) continue;  // supports v1
      const Eigen::Vector3d d = normal_[k].cross(v1);  // the direction orthogonal to v1 in line k's plane
      const double dn = d.norm();
      if (dn < 1e-6) continue;
      double phi = std::atan2(d.dot(b2), d.dot(b1));  // (-pi, pi]
      phi = std::fmod(phi + 2.0 * kPi, 0.5 * kPi);    // modulo 90 degrees
      const int bin = std::min(nb - 1, static_cast<int>(phi / (0.5 * kPi) * nb));
      hist[bin] += w_[k];
    }
    int peak = 0;
    double peak_val = -1.0;
    for (int b = 0; b < nb; ++b) {
      const double v = hist[(b + nb - 1) % nb] + hist[b] + hist[(b + 1) % nb];
      if (v > peak_val) {
        peak_val = v;
        peak = b;
      }
    }
    if (peak_val <= 0.0) continue;
    // Sub-bin peak position from the three bins (circular weighted mean).
    const double hm = hist[(peak + nb - 1) % nb], h0 = hist[peak], hp = hist[(peak + 1) % nb];
    const double off = (hp - hm) / std::max(1e-12, hm + h0 + hp);
    const double phi = (peak + 0.5 + off) * (0.5 * kPi) / nb;
    const Eigen::Vector3d v2 = std::cos(phi) * b1 + std::sin(phi) * b2;
    Eigen::Matrix3d V;
    V.col(0) = v1;
    V.col(1) = v2;
    V.col(2) = v1.cross(v2);
    // The carried-over triplet is kept unless a new one is clearly better (hysteresis keeps VPs
    // from flipping between near-equal explanations of the same lines).
    const double s = score(V, n);
    if (s > best_score * (have_carried ? cfg_.switch_ratio : 1.0)) {
      have_carried = false;
      best_score = s;
      best = V;
    }
  }
  if (best_score <= 0.0) {
    has_prev_ = false;
    return 0;
  }

  // Refinement: assign the lines, then Gauss-Newton on the triplet as one rotation V, so that the
  // Manhattan constraint holds exactly and each VP is weighted by what its lines really tell:
  // residual r_k = n_k . V e_j(k), V <- Exp(delta) V, so dr/ddelta = (V e_j) x n_k. Weights are
  // inverse variances: r_k = |m x d| sin(theta_k) with the segment's angle noise ~ 1 / L_k, so
  // w_k = L_k^2 / |m x d|^2, times a Cauchy weight with scale inlier_angle / 3.
  std::array<int, kMaxLines> lab{};
  std::array<int, 3> cnt{};
  Eigen::Matrix3d V = best;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  double wr2 = 0.0;
  int m = 0;
  for (int it = 0; it <= cfg_.refine_iterations; ++it) {
    cnt.fill(0);
    H.setZero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    wr2 = 0.0;
    m = 0;
    for (int k = 0; k < n; ++k) {
      lab[k] = -1;
      double best_r = sin2_thr_;
      for (int j = 0; j < 3; ++j) {
        const double r = residual_sin2(tang_[k], mid_[k], V.col(j));
        if (r < best_r) {
          best_r = r;
          lab[k] = j;
        }
      }
      if (lab[k] < 0) continue;
      ++cnt[lab[k]];
      const Eigen::Vector3d d = V.col(lab[k]);
      const double r = normal_[k].dot(d);
      const Eigen::Vector3d J = d.cross(normal_[k]);
      // Cauchy down-weighting of lines near the gate (chance alignments of clutter).
      // n . d = |m x d| sin(theta), theta the image angle at the midpoint, whose noise is ~ 1 / L.
      const double md = mid_[k].dot(d);
      const double q2 = std::max(1e-6, 1.0 - md * md);
      const double u2 = best_r / robust2_;
      const double w = w_[k] * w_[k] / (q2 * (1.0 + u2));
      H += w * J * J.transpose();
      g += w * r * J;
      wr2 += w * r * r;
      ++m;
    }
    // A rotation the lines do not constrain (e.g. about the only supported VP) stays put.
    H += (1e-9 * H.trace() + 1e-300) * Eigen::Matrix3d::Identity();
    if (it == cfg_.refine_iterations || m < 3) break;
    const Eigen::Vector3d delta = -H.ldlt().solve(g);
    const double ang = delta.norm();
    if (ang > 1e-12) V = Eigen::AngleAxisd(ang, delta / ang).toRotationMatrix() * V;
    if (ang < 1e-9) {
      it = cfg_.refine_iterations - 1;  // converged: one more pass for the final labels and H
    }
  }
  // Covariance of the rotation, s^2 H^-1, with s^2 the weighted residual variance.
  const double s2 = m > 3 ? wr2 / (m - 3) : 0.0;
  const Eigen::Matrix3d cov = s2 * H.inverse();

  // Identity and sign from the previous triplet.
  std::array<std::uint32_t, 3> ids{};
  std::array<bool, 3> taken{false, false, false};
  if (has_prev_) {
    const Eigen::Matrix3d P = R_cur_prev ? Eigen::Matrix3d(*R_cur_prev * prev_) : prev_;
    const double cos_thr = std::cos(cfg_.track_angle_deg * kPi / 180.0);
    for (int round = 0; round < 3; ++round) {
      int bj = -1, bp = -1;
      double bc = cos_thr;
      for (int j = 0; j < 3; ++j) {
        if (ids[j] != 0) continue;
        for (int p = 0; p < 3; ++p) {
          if (taken[p]) continue;
          const double c = std::abs(V.col(j).dot(P.col(p)));
          if (c >= bc) {
            bc = c;
            bj = j;
            bp = p;
          }
        }
      }
      if (bj < 0) break;
      ids[bj] = prev_id_[bp];
      taken[bp] = true;
      if (V.col(bj).dot(P.col(bp)) < 0.0) V.col(bj) = -V.col(bj);
    }
  }
  for (int j = 0; j < 3; ++j) {
    if (ids[j] != 0) continue;
    ids[j] = next_id_++;
    // New direction: point it forward (or right/down when it is in the image plane).
    const Eigen::Vector3d d = V.col(j);
    const double key = std::abs(d.z()) > 1e-3 ? d.z() : (std::abs(d.x()) > 1e-3 ? d.x() : d.y());
    if (key < 0.0) V.col(j) = -d;
  }
  prev_ = V;
  prev_id_ = ids;
  has_prev_ = true;

  // Report VPs with enough lines whose directions are well determined. A direction d = V e_j moves
  // by delta x d, so its covariance is [d]x cov [d]x^T; the larger eigenvalue is its weakest sigma.
  std::array<int, 3> slot{-1, -1, -1};
  for (int j = 0; j < 3; ++j) {
    if (cnt[j] < cfg_.min_lines_per_vp) continue;
    Eigen::Matrix3d dx;
    const Eigen::Vector3d d = V.col(j);
    dx << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(dx * cov * dx.transpose());
    const double sigma = std::sqrt(std::max(0.0, es.eigenvalues()(2)));
    if (!(sigma <= cfg_.max_sigma_deg * kPi / 180.0)) continue;
    const int sl = out->num_vps++;
    slot[j] = sl;
    out->dir[sl] = d;
    out->id[sl] = ids[j];
    out->num_lines[sl] = cnt[j];
    out->sigma_rad[sl] = std::max(cfg_.min_sigma_deg * kPi / 180.0, sigma);
  }
  for (int k = 0; k < n; ++k) assoc[src[k]] = lab[k] >= 0 ? slot[lab[k]] : -1;
  return out->num_vps;
}

}  // namespace plv::frontend
