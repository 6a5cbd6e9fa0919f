#include "plv/frontend/point_tracker.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <Eigen/Geometry>

namespace plv::frontend {

PointTracker::PointTracker(const CameraModel& cam, const PointTrackerConfig& cfg) : cam_(cam), cfg_(cfg) {
  cfg_.max_points = std::clamp(cfg_.max_points, 8, kMaxPoints);
  const std::size_t cap = kMaxPoints;
  for (auto* v : {&pts_, &next_pts_, &und_prev_, &und_cur_}) v->reserve(cap);
  uv_.reserve(cap);
  ids_.reserve(cap);
  ages_.reserve(cap);
  status_.reserve(cap);
  inlier_.reserve(cap);
  err_.reserve(cap);
  keypoints_.reserve(8192);
  const int gx = (cam_.width + cfg_.cell_px - 1) / cfg_.cell_px;
  const int gy = (cam_.height + cfg_.cell_px - 1) / cfg_.cell_px;
  cell_best_.assign(static_cast<std::size_t>(gx) * static_cast<std::size_t>(gy), -1);
  candidates_.reserve(cell_best_.size());
  mask_.create(cam_.height, cam_.width, CV_8UC1);
  // Pyramids at their final size, so that steady-state frames reuse the buffers.
  const cv::Mat blank(cam_.height, cam_.width, CV_8UC1, cv::Scalar(0));
  const cv::Size win(cfg_.klt_window, cfg_.klt_window);
  cv::buildOpticalFlowPyramid(blank, prev_pyr_, win, cfg_.klt_levels, true);
  cv::buildOpticalFlowPyramid(blank, cur_pyr_, win, cfg_.klt_levels, true);
}

void PointTracker::reset() {
  pts_.clear();
  uv_.clear();
  ids_.clear();
  ages_.clear();
  has_prev_ = false;
}

void PointTracker::track(const cv::Mat& gray, const Eigen::Matrix3d* R_cur_prev, FramePacket* out) {
  CV_Assert(gray.type() == CV_8UC1 && gray.cols == cam_.width && gray.rows == cam_.height);
  const cv::Size win(cfg_.klt_window, cfg_.klt_window);
  cv::buildOpticalFlowPyramid(gray, cur_pyr_, win, cfg_.klt_levels, true);
  num_tracked_ = num_lost_klt_ = num_rejected_ = num_new_ = 0;

  if (has_prev_ && !pts_.empty()) {
    const int n = static_cast<int>(pts_.size());
    // KLT starts at the rotation-only prediction x_cur ~ R_cur_prev x_prev when a prior is given,
    // otherwise at the previous position.
    next_pts_.clear();
    for (int i = 0; i < n; ++i) {
      Eigen::Vector2d px(static_cast<double>(pts_[i].x), static_cast<double>(pts_[i].y));
      if (R_cur_prev) {
        const Eigen::Vector3d r = *R_cur_prev * uv_[i].homogeneous();
        if (r.z() > 1e-6) {
          const Eigen::Vector2d pred = cam_.pixel_from_normalised(r.hnormalized());
          if (cam_.in_image(pred)) px = pred;
        }
      }
      next_pts_.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()));
    }
    const int flags = cv::OPTFLOW_USE_INITIAL_FLOW;
    const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, cfg_.klt_iterations, cfg_.klt_epsilon);
    cv::calcOpticalFlowPyrLK(prev_pyr_, cur_pyr_, pts_, next_pts_, status_, err_, win, cfg_.klt_levels, term, flags);

    // Keep tracks that KLT found inside the image and that undistort.
    int m = 0;
    und_prev_.clear();
    und_cur_.clear();
    const double f = cam_.focal();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d px(static_cast<double>(next_pts_[i].x), static_cast<double>(next_pts_[i].y));
      Eigen::Vector2d uv;
      if (!status_[i] || !cam_.in_image(px, cfg_.border_px) || !cam_.normalised_from_pixel(px, &uv)) {
        ++num_lost_klt_;
        continue;
      }
      und_prev_.emplace_back(static_cast<float>(uv_[i].x() * f), static_cast<float>(uv_[i].y() * f));
      und_cur_.emplace_back(static_cast<float>(uv.x() * f), static_cast<float>(uv.y() * f));
      pts_[m] = next_pts_[i];
      uv_[m] = uv;
      ids_[m] = ids_[i];
      ages_[m] = ages_[i] + 1;
      ++m;
    }
    pts_.resize(m);
    uv_.resize(m);
    ids_.resize(m);
    ages_.resize(m);

    // Outlier rejection: with a rotation prior, two-point RANSAC on the translation direction;
    // without, RANSAC on the fundamental matrix of the undistorted (focal-scaled) coordinates.
    bool have_mask = false;
    if (R_cur_prev && m >= 8) {
      inlier_.resize(static_cast<std::size_t>(m));
      have_mask = ransac_translation(*R_cur_prev, m);
    } else if (m >= 16) {
      inlier_.assign(static_cast<std::size_t>(m), 1);
      const cv::Mat F = cv::findFundamentalMat(und_prev_, und_cur_, cv::FM_RANSAC, cfg_.ransac_threshold_px,
                                               cfg_.ransac_confidence, cfg_.ransac_iterations, inlier_);
      have_mask = !F.empty() && static_cast<int>(inlier_.size()) == m;
    }
    if (have_mask) {
      int k = 0;
      for (int i = 0; i < m; ++i) {
        if (!inlier_[i]) {
          ++num_rejected_;
          continue;
        }
        pts_[k] = pts_[i];
        uv_[k] = uv_[i];
        ids_[k] = ids_[i];
        ages_[k] = ages_[i];
        ++k;
      }
      pts_.resize(k);
      uv_.resize(k);
      ids_.resize(k);
      ages_.resize(k);
    }
    num_tracked_ = static_cast<int>(pts_.size());
  } else {
    reset();
  }

  // FAST over the whole image costs ~0.8 ms: only when enough tracks were lost (or at the start).
  const int n_live = static_cast<int>(pts_.size());
  if (n_live < std::min(cfg_.redetect_below, cfg_.max_points) || n_live == 0) detect_new(gray);

  out->num_points = static_cast<int>(pts_.size());
  for (int i = 0; i < out->num_points; ++i) {
    PointFeature& p = out->points[i];
    p.track_id = ids_[i];
    p.uv = uv_[i];
    p.px = Eigen::Vector2f(pts_[i].x, pts_[i].y);
    p.age = ages_[i];
  }
  std::swap(prev_pyr_, cur_pyr_);
  has_prev_ = true;
}

bool PointTracker::ransac_translation(const Eigen::Matrix3d& R, int m) {
  // With R known, x2^T [t]x R x1 = t . (R x1 x x2) = 0: every pair gives a plane a_i for t, two give
  // t = a_i x a_j. A point is an inlier if it is within the threshold of its epipolar line, or if it
  // already agrees with the rotation alone (a distant point, or no translation: no evidence on t).
  const double f = cam_.focal();
  const double thr = cfg_.ransac_threshold_px / f;
  std::array<Eigen::Vector3d, kMaxPoints> rx1, x2;
  std::array<bool, kMaxPoints> rot_ok;
  std::array<int, kMaxPoints> informative;
  int ni = 0;
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector3d x1(static_cast<double>(und_prev_[i].x) / f, static_cast<double>(und_prev_[i].y) / f, 1.0);
    rx1[i] = R * x1;
    x2[i] = Eigen::Vector3d(static_cast<double>(und_cur_[i].x) / f, static_cast<double>(und_cur_[i].y) / f, 1.0);
    rot_ok[i] = rx1[i].z() > 1e-6 && (rx1[i].hnormalized() - x2[i].head<2>()).norm() < thr;
    if (!rot_ok[i]) informative[ni++] = i;
  }
  const auto epi_ok = [&](const Eigen::Vector3d& t, int i) {
    const Eigen::Vector3d l = t.cross(rx1[i]);
    const double nl = l.head<2>().norm();
    return nl > 1e-12 && std::abs(l.dot(x2[i])) / nl < thr;
  };
  int best_count = -1;
  Eigen::Vector3d best_t = Eigen::Vector3d::Zero();
  if (ni >= 2) {
    for (int it = 0; it < cfg_.ransac_iterations; ++it) {
      rng_ = rng_ * 6364136223846793005ULL + 1442695040888963407ULL;
      const int a = informative[(rng_ >> 33) % static_cast<std::uint64_t>(ni)];
      rng_ = rng_ * 6364136223846793005ULL + 1442695040888963407ULL;
      const int b = informative[(rng_ >> 33) % static_cast<std::uint64_t>(ni)];
      if (a == b) continue;
      const Eigen::Vector3d t = rx1[a].cross(x2[a]).cross(rx1[b].cross(x2[b]));
      if (t.norm() < 1e-12) continue;
      int count = 0;
      for (int j = 0; j < ni; ++j) count += epi_ok(t, informative[j]);
      if (count > best_count) {
        best_count = count;
        best_t = t;
        if (count == ni) break;
      }
    }
  }
  // A translation supported by only a few points (no real baseline: the informative points are
  // noise or outliers) is not evidence; then only the rotation decides.
  const bool use_t = best_count >= std::max(5, (3 * ni) / 10);
  for (int i = 0; i < m; ++i) inlier_[i] = rot_ok[i] || (use_t && epi_ok(best_t, i));
  return true;
}

void PointTracker::detect_new(const cv::Mat& gray) {
  // Mask: free where no track is within min_distance and inside the border.
  mask_.setTo(cv::Scalar(0));
  const int b = cfg_.border_px;
  mask_(cv::Rect(b, b, cam_.width - 2 * b, cam_.height - 2 * b)).setTo(cv::Scalar(255));
  for (const cv::Point2f& p : pts_) {
    cv::circle(mask_, cv::Point(cvRound(p.x), cvRound(p.y)), cfg_.min_distance_px, cv::Scalar(0), cv::FILLED);
  }
  const int gx = (cam_.width + cfg_.cell_px - 1) / cfg_.cell_px;
  const int need = cfg_.max_points - static_cast<int>(pts_.size());
  for (int pass = 0; pass < 2; ++pass) {
    const int thr = pass == 0 ? cfg_.fast_threshold : cfg_.fast_threshold_low;
    cv::FAST(gray, keypoints_, thr, true);
    std::fill(cell_best_.begin(), cell_best_.end(), -1);
    for (int i = 0; i < static_cast<int>(keypoints_.size()); ++i) {
      const cv::KeyPoint& kp = keypoints_[i];
      const int x = cvRound(kp.pt.x), y = cvRound(kp.pt.y);
      if (x < 0 || y < 0 || x >= cam_.width || y >= cam_.height || !mask_.at<unsigned char>(y, x)) continue;
      const int c = (y / cfg_.cell_px) * gx + x / cfg_.cell_px;
      if (cell_best_[c] < 0 || keypoints_[cell_best_[c]].response < kp.response) cell_best_[c] = i;
    }
    candidates_.clear();
    for (int c : cell_best_)
      if (c >= 0) candidates_.push_back(c);
    if (pass == 0 && static_cast<int>(candidates_.size()) < need) continue;  // retry with the low threshold
    break;
  }
  std::sort(candidates_.begin(), candidates_.end(),
            [this](int a, int c) { return keypoints_[a].response > keypoints_[c].response; });
  for (int idx : candidates_) {
    if (static_cast<int>(pts_.size()) >= cfg_.max_points) break;
    const cv::Point2f p = keypoints_[idx].pt;
    const int x = cvRound(p.x), y = cvRound(p.y);
    if (!mask_.at<unsigned char>(y, x)) continue;  // a stronger new corner is too close
    Eigen::Vector2d uv;
    if (!cam_.normalised_from_pixel(Eigen::Vector2d(static_cast<double>(p.x), static_cast<double>(p.y)), &uv)) continue;
    cv::circle(mask_, cv::Point(x, y), cfg_.min_distance_px, cv::Scalar(0), cv::FILLED);
    pts_.push_back(p);
    uv_.push_back(uv);
    ids_.push_back(next_id_++);
    ages_.push_back(1);
    ++num_new_;
  }
}

const cv::Mat* PointTracker::pyramid_level(int level) const {
  // After track() the current frame's pyramid is prev_pyr_; with derivatives the images are at the
  // even indices.
  const std::size_t k = 2 * static_cast<std::size_t>(level);
  if (!has_prev_ || level < 1 || level > cfg_.klt_levels || k >= prev_pyr_.size()) return nullptr;
  return &prev_pyr_[k];
}

}  // namespace plv::frontend
