#pragma once
// Ray-casting renderer of a Scene through the distorted camera (plv::CameraModel, docs/render.md).
//
// Construction precomputes, for every pixel, its undistorted normalised ray (x, y) and the Jacobian
// J = d(x, y) / d(u, v), and for every 16 x 16 tile the bounding box of its rays. Per frame:
//   1. culling: each box, clipped to the half-space in front of the camera (z > 1 mm), is projected onto
//      the normalised plane; it is a candidate of the tiles its projection's bounding box overlaps;
//   2. one ray per pixel: the nearest of the room's exit and the candidate boxes' entries; the hit
//      face's texture is box-filtered over the pixel's footprint (the parallelogram spanned by the
//      ray's derivatives J, intersected with the face's plane), then lit by the face's factor;
//   3. pixels whose surface differs from a 4-neighbour's (silhouettes and creases) are re-rendered
//      with 3 x 3 sub-pixel rays (x + J d, d in {-1/3, 0, 1/3}^2) and averaged: anti-aliased edges;
//   4. sensor noise: N(0, sigma^2) per pixel from a counter-based hash of (seed, frame, pixel), then
//      rounding to 8 bits.
// Every pixel is a pure function of (scene, pose, seed, frame, pixel), so the output does not depend
// on how frames are distributed over threads. A Renderer is immutable after construction; each
// thread renders with its own Workspace.
#include <cstdint>
#include <string>
#include <vector>

#include "plv/camera/euroc_cam0.hpp"
#include "plv/estimator/types.hpp"
#include "plv/render/scene.hpp"

namespace plv::render {

struct RenderOptions {
  float pixel_noise_sigma = 1.5F;  ///< [grey levels] white sensor noise
  std::uint64_t noise_seed = 0;    ///< seed of the pixel noise
  bool culling = true;             ///< per-tile box culling (false: test every box; same image)
  bool edge_supersampling = true;  ///< 3 x 3 rays at surface boundaries
};

/// Per-thread scratch buffers (allocated once, by Renderer::make_workspace).
struct Workspace {
  std::vector<std::uint16_t> surface;    ///< per pixel: surface id of the centre ray
  std::vector<float> grey;               ///< per pixel: grey before noise
  std::vector<std::uint64_t> tile_mask;  ///< per tile: candidate boxes (bit b = boxes[b])
  std::vector<std::uint8_t> edge;        ///< per pixel: needs supersampling
};

class Renderer {
 public:
  /// Fails (ok() false, error() says why) if the scene has more than Scene::kMaxBoxes boxes or no
  /// pixel ray can be computed.
  Renderer(const CameraModel& cam, Scene scene, const RenderOptions& opt = {});

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const CameraModel& camera() const { return cam_; }
  const Scene& scene() const { return scene_; }
  /// Pixels whose undistortion did not converge (rendered black); 0 for EuRoC's cam0.
  int invalid_pixels() const { return invalid_pixels_; }

  Workspace make_workspace() const;
  /// Render frame `frame` (noise counter) seen from the camera pose (R_G_C, p_C_in_G) into `out`
  /// (width * height bytes, row-major mono8).
  void render(const Mat3& R_G_C, const Vec3& p_C_in_G, std::uint64_t frame, Workspace& ws, std::uint8_t* out) const;

  /// The undistorted normalised ray of pixel (u, v) as the renderer casts it (z = 1).
  Vec3 pixel_ray(int u, int v) const;

 private:
  struct PixelRay {
    float x, y;                ///< normalised undistorted
    float j00, j01, j10, j11;  ///< d(x, y) / d(u, v)
  };
  struct TileBounds {
    float x0, x1, y0, y1;
  };
  struct Frame;  // per-frame pose in float

  void cull(const Frame& f, Workspace& ws) const;
  float sample(const Frame& f, std::uint64_t candidates, float x, float y, float dxu, float dyu, float dxv, float dyv,
               std::uint16_t* surface) const;

  static constexpr int kTile = 16;
  CameraModel cam_;
  Scene scene_;
  RenderOptions opt_;
  std::string error_;
  int invalid_pixels_ = 0;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<PixelRay> rays_;
  std::vector<TileBounds> tiles_;
};

}  // namespace plv::render
