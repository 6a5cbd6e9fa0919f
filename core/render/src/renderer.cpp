#include "plv/render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace plv::render {
namespace {

constexpr std::uint16_t kNoSurface = 0xFFFF;

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

// Approximately standard normal from 64 hash bits: the sum of four 16-bit uniforms (Irwin-Hall, n = 4),
// centred and scaled to unit variance. Exact arithmetic up to one float rounding: bit-reproducible.
float hash_normal(std::uint64_t h) {
  const std::uint64_t s = (h & 0xFFFFU) + ((h >> 16U) & 0xFFFFU) + ((h >> 32U) & 0xFFFFU) + (h >> 48U);
  // mean 4 * 65535 / 2, variance 4 * (65536^2 - 1) / 12
  constexpr double kMean = 131070.0;
  constexpr double kInvStd = 2.6429019e-05;  // 1 / sqrt(4 (65536^2 - 1) / 12)
  return static_cast<float>((static_cast<double>(s) - kMean) * kInvStd);
}

}  // namespace

struct Renderer::Frame {
  Eigen::Matrix3f R_G_C;
  Vec3f o;  // camera centre in G
};

Renderer::Renderer(const CameraModel& cam, Scene scene, const RenderOptions& opt)
    : cam_(cam), scene_(std::move(scene)), opt_(opt) {
  if (cam_.width <= 0 || cam_.height <= 0 || cam_.width > 8192 || cam_.height > 8192) {
    error_ =
        "renderer: image size " + std::to_string(cam_.width) + "x" + std::to_string(cam_.height) + " outside 1..8192";
    return;
  }
  if (scene_.boxes.size() > static_cast<std::size_t>(Scene::kMaxBoxes)) {
    error_ = "renderer: scene has " + std::to_string(scene_.boxes.size()) + " boxes, at most " +
             std::to_string(Scene::kMaxBoxes) + " supported";
    return;
  }
  for (const Box& b : scene_.boxes)
    for (const std::uint16_t m : b.material)
      if (m >= scene_.materials.size()) {
        error_ = "renderer: a box refers to material " + std::to_string(m) + " of " +
                 std::to_string(scene_.materials.size());
        return;
      }
  for (const std::uint16_t m : scene_.room.material)
    if (m >= scene_.materials.size()) {
      error_ = "renderer: the room refers to material " + std::to_string(m) + " of " +
               std::to_string(scene_.materials.size());
      return;
    }
  const int W = cam_.width, H = cam_.height;
  rays_.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      Vec2 xn;
      Mat2 J;
      PixelRay& r = rays_[static_cast<std::size_t>(v) * W + u];
      if (cam_.normalised_from_pixel_newton(Vec2(u, v), &xn, &J)) {
        r = PixelRay{static_cast<float>(xn.x()),  static_cast<float>(xn.y()),  static_cast<float>(J(0, 0)),
                     static_cast<float>(J(0, 1)), static_cast<float>(J(1, 0)), static_cast<float>(J(1, 1))};
      } else {
        r = PixelRay{std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 0, 0};
        ++invalid_pixels_;
      }
    }
  if (invalid_pixels_ == W * H) {
    error_ = "renderer: the camera's distortion cannot be inverted at any pixel";
    return;
  }
  tiles_x_ = (W + kTile - 1) / kTile;
  tiles_y_ = (H + kTile - 1) / kTile;
  tiles_.resize(static_cast<std::size_t>(tiles_x_) * tiles_y_);
  for (int ty = 0; ty < tiles_y_; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx) {
      TileBounds b{std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                   std::numeric_limits<float>::max(), -std::numeric_limits<float>::max()};
      for (int v = ty * kTile; v < std::min(H, (ty + 1) * kTile); ++v)
        for (int u = tx * kTile; u < std::min(W, (tx + 1) * kTile); ++u) {
          const PixelRay& r = rays_[static_cast<std::size_t>(v) * W + u];
          if (std::isnan(r.x)) continue;
          // Half a pixel around the centre: covers the sub-pixel rays.
          const float ex = 0.5F * (std::abs(r.j00) + std::abs(r.j01)), ey = 0.5F * (std::abs(r.j10) + std::abs(r.j11));
          b.x0 = std::min(b.x0, r.x - ex);
          b.x1 = std::max(b.x1, r.x + ex);
          b.y0 = std::min(b.y0, r.y - ey);
          b.y1 = std::max(b.y1, r.y + ey);
        }
      tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx] = b;
    }
}

Workspace Renderer::make_workspace() const {
  Workspace ws;
  const std::size_t n = static_cast<std::size_t>(cam_.width) * static_cast<std::size_t>(cam_.height);
  ws.surface.resize(n);
  ws.grey.resize(n);
  ws.edge.resize(n);
  ws.tile_mask.resize(tiles_.size());
  return ws;
}

Vec3 Renderer::pixel_ray(int u, int v) const {
  const PixelRay& r = rays_[static_cast<std::size_t>(v) * cam_.width + u];
  return Vec3(static_cast<double>(r.x), static_cast<double>(r.y), 1.0);
}

void Renderer::cull(const Frame& f, Workspace& ws) const {
  const std::uint64_t all = scene_.boxes.size() >= 64 ? ~0ULL : ((1ULL << scene_.boxes.size()) - 1ULL);
  if (!opt_.culling) {
    std::fill(ws.tile_mask.begin(), ws.tile_mask.end(), all);
    return;
  }
  std::fill(ws.tile_mask.begin(), ws.tile_mask.end(), 0ULL);
  const Eigen::Matrix3f R_C_G = f.R_G_C.transpose();
  constexpr float kMinDepth = 1e-3F;
  for (std::size_t b = 0; b < scene_.boxes.size(); ++b) {
    const Box& box = scene_.boxes[b];
    // The part of the box in front of the plane z = kMinDepth is the convex hull of its corners in
    // front and of the points where its edges cross the plane; its projection lies in the bounding
    // box of theirs.
    Vec3f q[8];
    int in_front = 0;
    for (int c = 0; c < 8; ++c) {
      const Vec3f corner((c & 1) != 0 ? box.hi.x() : box.lo.x(), (c & 2) != 0 ? box.hi.y() : box.lo.y(),
                         (c & 4) != 0 ? box.hi.z() : box.lo.z());
      q[c] = R_C_G * (corner - f.o);
      if (q[c].z() > kMinDepth) ++in_front;
    }
    if (in_front == 0) continue;  // entirely behind the camera plane
    float x0 = std::numeric_limits<float>::max(), x1 = -x0, y0 = x0, y1 = -x0;
    const auto add = [&](const Vec3f& p) {
      const float x = p.x() / p.z(), y = p.y() / p.z();
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    };
    for (int c = 0; c < 8; ++c) {
      if (q[c].z() > kMinDepth) add(q[c]);
      if (in_front == 8) continue;
      for (const int bit : {1, 2, 4}) {  // the edges from corner c to corners with one more bit set
        const int e = c | bit;
        if (e == c) continue;
        const bool fc = q[c].z() > kMinDepth, fe = q[e].z() > kMinDepth;
        if (fc == fe) continue;
        const float s = (kMinDepth - q[c].z()) / (q[e].z() - q[c].z());
        Vec3f p = q[c] + s * (q[e] - q[c]);
        p.z() = kMinDepth;
        add(p);
      }
    }
    const std::uint64_t bit = 1ULL << b;
    for (std::size_t t = 0; t < tiles_.size(); ++t) {
      const TileBounds& tb = tiles_[t];
      if (tb.x0 <= x1 && x0 <= tb.x1 && tb.y0 <= y1 && y0 <= tb.y1) ws.tile_mask[t] |= bit;
    }
  }
}

float Renderer::sample(const Frame& f, std::uint64_t candidates, float x, float y, float dxu, float dyu, float dxv,
                       float dyv, std::uint16_t* surface) const {
  const Eigen::Matrix3f& R = f.R_G_C;
  const Vec3f d = R.col(0) * x + R.col(1) * y + R.col(2);
  const Vec3f inv = safe_inverse(d);
  Hit hit = room_exit(scene_.room, f.o, inv);
  const Box* box = &scene_.room;
  if (candidates != 0) {
    while (candidates != 0) {
      const int b = __builtin_ctzll(candidates);
      candidates &= candidates - 1ULL;
      float t = 0.0F;
      int face = 0;
      if (box_entry(scene_.boxes[static_cast<std::size_t>(b)], f.o, inv, hit.t, &t, &face)) {
        hit.t = t;
        hit.box = b;
        hit.face = face;
      }
    }
    if (hit.box >= 0) box = &scene_.boxes[static_cast<std::size_t>(hit.box)];
  }
  *surface = static_cast<std::uint16_t>(hit.surface());
  const int a = hit.face / 2;
  int ua = 0, va = 0;
  texture_axes(a, &ua, &va);
  const Vec3f p = f.o + hit.t * d;
  // Footprint: the derivatives of the hit point along the pixel axes, dP = t (dd - d dd_a / d_a).
  const Vec3f ddu = R.col(0) * dxu + R.col(1) * dyu;
  const Vec3f ddv = R.col(0) * dxv + R.col(1) * dyv;
  const float inv_da = inv[a];
  const Vec3f dPu = hit.t * (ddu - d * (ddu[a] * inv_da));
  const Vec3f dPv = hit.t * (ddv - d * (ddv[a] * inv_da));
  const float hu = 0.5F * (std::abs(dPu[ua]) + std::abs(dPv[ua]));
  const float hv = 0.5F * (std::abs(dPu[va]) + std::abs(dPv[va]));
  const auto fi = static_cast<std::size_t>(hit.face);
  const Material& m = scene_.materials[box->material[fi]];
  return box->shade[fi] * m.filtered(p[ua] + box->u_offset, p[va] + box->v_offset, hu, hv);
}

void Renderer::render(const Mat3& R_G_C, const Vec3& p_C_in_G, std::uint64_t frame, Workspace& ws,
                      std::uint8_t* out) const {
  Frame f;
  f.R_G_C = R_G_C.cast<float>();
  f.o = p_C_in_G.cast<float>();
  cull(f, ws);
  const int W = cam_.width, H = cam_.height;
  // 1. One ray per pixel.
  for (int v = 0; v < H; ++v) {
    const std::uint64_t* row_tiles = &ws.tile_mask[static_cast<std::size_t>(v / kTile) * tiles_x_];
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const PixelRay& r = rays_[i];
      if (std::isnan(r.x)) {
        ws.surface[i] = kNoSurface;
        ws.grey[i] = 0.0F;
        continue;
      }
      ws.grey[i] = sample(f, row_tiles[u / kTile], r.x, r.y, r.j00, r.j10, r.j01, r.j11, &ws.surface[i]);
    }
  }
  // 2. Anti-aliasing: 3 x 3 rays where the surface changes between 4-neighbours.
  if (opt_.edge_supersampling) {
    std::fill(ws.edge.begin(), ws.edge.end(), std::uint8_t{0});
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        if (u + 1 < W && ws.surface[i] != ws.surface[i + 1]) ws.edge[i] = ws.edge[i + 1] = 1;
        if (v + 1 < H && ws.surface[i] != ws.surface[i + W]) ws.edge[i] = ws.edge[i + W] = 1;
      }
    constexpr float kStep = 1.0F / 3.0F;
    for (int v = 0; v < H; ++v) {
      const std::uint64_t* row_tiles = &ws.tile_mask[static_cast<std::size_t>(v / kTile) * tiles_x_];
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        const PixelRay& r = rays_[i];
        if (ws.edge[i] == 0 || std::isnan(r.x)) continue;
        float sum = 0.0F;
        std::uint16_t s = 0;
        for (int sy = -1; sy <= 1; ++sy)
          for (int sx = -1; sx <= 1; ++sx) {
            const float du = kStep * static_cast<float>(sx), dv = kStep * static_cast<float>(sy);
            sum += sample(f, row_tiles[u / kTile], r.x + r.j00 * du + r.j01 * dv, r.y + r.j10 * du + r.j11 * dv,
                          kStep * r.j00, kStep * r.j10, kStep * r.j01, kStep * r.j11, &s);
          }
        ws.grey[i] = sum * (1.0F / 9.0F);
      }
    }
  }
  // 3. Sensor noise and quantisation.
  const float sigma = opt_.pixel_noise_sigma;
  const std::uint64_t frame_key = mix64(opt_.noise_seed ^ mix64(frame));
  for (std::size_t i = 0; i < ws.grey.size(); ++i) {
    float g = ws.grey[i];
    if (sigma > 0.0F) g += sigma * hash_normal(mix64(frame_key + i));
    g = std::floor(g + 0.5F);
    out[i] = static_cast<std::uint8_t>(g < 0.0F ? 0.0F : (g > 255.0F ? 255.0F : g));
  }
}

}  // namespace plv::render
