#pragma once
// The front end's per-frame output: a fixed-capacity measurement packet (no heap). Coordinates are
// undistorted normalised (x/z, y/z); distorted pixel positions are kept for drawing and debugging.
#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace plv::frontend {

inline constexpr int kMaxPoints = 256;  ///< point tracks per frame
inline constexpr int kMaxLines = 128;   ///< line tracks per frame
inline constexpr int kMaxVps = 3;       ///< one Manhattan triplet

struct PointFeature {
  std::uint64_t track_id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  ///< normalised undistorted
  Eigen::Vector2f px = Eigen::Vector2f::Zero();  ///< distorted pixel
  int age = 1;                                   ///< frames this track has been seen, including this one
};

struct LineFeature {
  std::uint64_t track_id = 0;
  Eigen::Vector2d uv_s = Eigen::Vector2d::Zero(), uv_e = Eigen::Vector2d::Zero();  ///< normalised undistorted
  Eigen::Vector2f px_s = Eigen::Vector2f::Zero(), px_e = Eigen::Vector2f::Zero();  ///< distorted pixels
  int age = 1;
  int vp = -1;  ///< index into FramePacket::vps, -1 = not associated (non-structural)
};

struct VanishingPoint {
  std::uint32_t id = 0;                              ///< stable while the direction stays tracked
  Eigen::Vector3d dir_C = Eigen::Vector3d::UnitZ();  ///< unit direction in the camera frame
  double sigma_rad = 0.0;                            ///< angular standard deviation of dir_C
  int num_lines = 0;
  std::array<std::uint64_t, kMaxLines> line_ids{};  ///< track ids of its lines
};

/// The image checks' verdict on the frame (core/health ImageMonitor, run by the engine's front-end half
/// before the front end; docs/health.md "Images"). usable = false: the frame never reached the front end
/// (the packet holds no features) and must not be used.
struct ImageFlags {
  bool usable = true;
  bool frozen = false;
  bool black = false;
  bool saturated = false;
};

struct FramePacket {
  std::int64_t t_ns = 0;
  ImageFlags image;
  int num_points = 0;
  std::array<PointFeature, kMaxPoints> points;
  int num_lines = 0;
  std::array<LineFeature, kMaxLines> lines;
  int num_vps = 0;
  std::array<VanishingPoint, kMaxVps> vps;

  void clear(std::int64_t t) {
    t_ns = t;
    image = ImageFlags{};
    num_points = num_lines = num_vps = 0;
  }
};

}  // namespace plv::frontend
