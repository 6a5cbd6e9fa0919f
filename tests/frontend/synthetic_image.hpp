#pragma once
// A deterministic textured test image (blurred uniform noise plus a few filled polygons).
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace plv::frontend::test {

inline cv::Mat textured_image(int width, int height, std::uint64_t seed) {
  cv::Mat noise(height, width, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat img;
  cv::GaussianBlur(noise, img, cv::Size(0, 0), 2.0);
  for (int i = 0; i < 12; ++i) {
    const cv::Point c(rng.uniform(40, width - 40), rng.uniform(40, height - 40));
    const cv::Point pts[4] = {c + cv::Point(-rng.uniform(15, 60), -rng.uniform(15, 60)),
                              c + cv::Point(rng.uniform(15, 60), -rng.uniform(15, 60)),
                              c + cv::Point(rng.uniform(15, 60), rng.uniform(15, 60)),
                              c + cv::Point(-rng.uniform(15, 60), rng.uniform(15, 60))};
    cv::fillConvexPoly(img, pts, 4, cv::Scalar(rng.uniform(0, 256)), cv::LINE_AA);
  }
  return img;
}

}  // namespace plv::frontend::test
