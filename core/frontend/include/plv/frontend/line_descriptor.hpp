#pragma once
// An LBD-like line band descriptor (after Zhang & Koch 2013), written on plain pixel access so that it
// needs only OpenCV core: the support region of a segment is m bands of w rows parallel to it; at
// each sample along the segment and for each band, the gradient projected on the segment direction d
// and its left normal n is summed in four parts (d+, d-, n+, n-) with a Gaussian weight across the
// region. The descriptor is the mean and the standard deviation of those 4-vectors along the segment
// for every band (8 m values), each half normalised, clamped at 0.4 and the whole renormalised, so it
// is invariant to the segment's length and to affine intensity changes. Distance: L2 in [0, 2].
#include <array>
#include <opencv2/core.hpp>

#include "plv/frontend/line_detector.hpp"

namespace plv::frontend {

inline constexpr int kLbdBands = 5;      ///< m
inline constexpr int kLbdBandWidth = 3;  ///< w [px]
inline constexpr int kLbdDim = 8 * kLbdBands;

struct LineDescriptor {
  std::array<float, kLbdDim> v{};
  bool valid = false;  ///< false if too little of the support region is inside the image
};

/// Describe a segment (full-resolution pixels) on a CV_8UC1 image; at most `max_samples` samples
/// along it, spaced at least 1 px.
void compute_line_descriptor(const cv::Mat& gray, const Segment& seg, LineDescriptor* out, int max_samples = 32);

/// L2 distance; 2 (the maximum) if either is invalid.
float descriptor_distance(const LineDescriptor& a, const LineDescriptor& b);

}  // namespace plv::frontend
