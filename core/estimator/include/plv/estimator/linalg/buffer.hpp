#pragma once
// Fixed-capacity, 64-byte aligned matrix storage viewed through Eigen::Map.
//
// Eigen refuses plain fixed-size objects over 128 KiB (they could land on the stack); the filter's
// covariance and update workspaces are larger for N >= 20. Buffer keeps their storage inside the
// (heap- or statically-allocated) filter object and exposes fixed-size maps, so no such object is
// ever created as a temporary: code that would need one does not compile.
#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace plv::linalg {

template <int R, int C>
class Buffer {
 public:
  using Fixed = Eigen::Matrix<double, R, C>;
  using MapT = Eigen::Map<Fixed, Eigen::Aligned64>;
  using ConstMapT = Eigen::Map<const Fixed, Eigen::Aligned64>;
  static constexpr int kRows = R;
  static constexpr int kCols = C;

  MapT m() { return MapT(data_.data()); }
  ConstMapT m() const { return ConstMapT(data_.data()); }
  double* data() { return data_.data(); }
  const double* data() const { return data_.data(); }
  double& operator()(int i, int j) { return data_[static_cast<std::size_t>(j) * R + i]; }
  double operator()(int i, int j) const { return data_[static_cast<std::size_t>(j) * R + i]; }

 private:
  alignas(64) std::array<double, static_cast<std::size_t>(R) * C> data_{};
};

}  // namespace plv::linalg
