#pragma once
// Procedural surface textures, evaluated box-filtered over a pixel's footprint (analytic
// anti-aliasing of texture edges). One family covers bricks, tiles, checkers, panels and window panes:
// a grid of cells (cell_u x cell_v, texture units = metres on the surface) separated by mortar
// joints of width `mortar` (the first `mortar` of each cell along each axis), odd rows shifted along
// u by `row_shift` cells. A cell's grey is
//   kChecker: lo or hi by the parity of (i + j);
//   kMosaic:  one of four levels between lo and hi, chosen by a hash of (seed, i, j);
// the mortar is `mortar_grey`. Filtering: the footprint [u-hu, u+hu] x [v-hv, v+hv] is cut along the
// piecewise-constant pattern and the pieces' greys are averaged by area (exact box filter). A footprint
// wider than a cell along either axis gets the texture's mean grey (far away, no detail resolvable).
#include <cmath>
#include <cstdint>

namespace plv::render {

enum class Pattern : std::uint8_t { kChecker, kMosaic };

struct Material {
  Pattern pattern = Pattern::kMosaic;
  float cell_u = 0.5F, cell_v = 0.5F;  ///< [m] cell period along u and v
  float mortar = 0.0F;                 ///< [m] joint width (0: none); < cell sizes
  float row_shift = 0.0F;              ///< odd rows shifted by this fraction of a cell along u
  float lo = 60.0F, hi = 200.0F;       ///< [grey levels] cell greys
  float mortar_grey = 128.0F;          ///< [grey levels]
  float shade = 1.0F;                  ///< multiplies the grey (brightness of the material)
  std::uint32_t seed = 0;              ///< mosaic hash seed

  /// Grey of cell (i, j) before shading.
  float cell_grey(std::int64_t i, std::int64_t j) const;
  /// Area mean of the pattern before shading.
  float mean_grey() const;
  /// Box-filtered, shaded grey at (u, v) over the half-widths hu, hv >= 0 (see the file comment).
  float filtered(float u, float v, float hu, float hv) const;
};

/// A uniform material (the same grey everywhere), for tests.
Material uniform_material(float grey);

// ---- inline definitions (the renderer's inner loop) ----

namespace detail {

inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

// Pieces of a 1-D partition with period c, mortar [k c, k c + m) and cell k on [k c + m, (k+1) c),
// overlapping [a, b] with b - a < c (so at most 4 pieces; 5 slots for rounding slivers).
struct Piece {
  std::int64_t cell;
  bool mortar;
  float length;
};
constexpr int kMaxPieces = 5;

inline int pieces(float a, float b, float c, float inv_c, float m, Piece* out) {
  int n = 0;
  auto k = static_cast<std::int64_t>(std::floor(a * inv_c));
  float start = static_cast<float>(k) * c;
  float x = a;
  while (x < b && n < kMaxPieces) {
    if (x < start + m) {
      const float e = start + m < b ? start + m : b;
      out[n++] = Piece{k, true, e - x};
      x = e;
    } else {
      const float e = start + c < b ? start + c : b;
      if (e > x) {
        out[n++] = Piece{k, false, e - x};
        x = e;
      }
      ++k;
      start = static_cast<float>(k) * c;
    }
  }
  if (n == 0) out[n++] = Piece{k, false, 1.0F};  // degenerate interval: a point sample
  return n;
}

// Whether [a, b] lies in a single piece of the partition; if so, its cell and kind.
inline bool single_piece(float a, float b, float c, float inv_c, float m, std::int64_t* cell, bool* mortar) {
  const float k = std::floor(a * inv_c);
  if (std::floor(b * inv_c) != k) return false;
  const float fa = a - k * c, fb = b - k * c;
  if (fa >= m) {
    *mortar = false;
  } else if (fb < m) {
    *mortar = true;
  } else {
    return false;
  }
  *cell = static_cast<std::int64_t>(k);
  return true;
}

}  // namespace detail

inline float Material::cell_grey(std::int64_t i, std::int64_t j) const {
  if (pattern == Pattern::kChecker) return ((i + j) & 1) != 0 ? hi : lo;
  const std::uint64_t h = detail::mix64((static_cast<std::uint64_t>(seed) << 32U) ^
                                        (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL) ^
                                        (static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL));
  const auto level = static_cast<float>(h >> 62U);  // 0..3
  return lo + (hi - lo) * level * (1.0F / 3.0F);
}

inline float Material::filtered(float u, float v, float hu, float hv) const {
  if (!(2.0F * hu < cell_u) || !(2.0F * hv < cell_v)) return mean_grey();  // also NaN footprints
  const float min_h = 1e-4F;  // 0.1 mm, well above float resolution at room scale
  if (hu < min_h) hu = min_h;
  if (hv < min_h) hv = min_h;
  const float iu = 1.0F / cell_u, iv = 1.0F / cell_v;
  // Fast path: the footprint inside one piece along both axes (most pixels).
  std::int64_t kv = 0, ku = 0;
  bool mv = false, mu = false;
  if (detail::single_piece(v - hv, v + hv, cell_v, iv, mortar, &kv, &mv)) {
    if (mv) return shade * mortar_grey;
    const float shift = (kv & 1) != 0 ? row_shift * cell_u : 0.0F;
    if (detail::single_piece(u - hu - shift, u + hu - shift, cell_u, iu, mortar, &ku, &mu))
      return shade * (mu ? mortar_grey : cell_grey(ku, kv));
  }
  detail::Piece pv[detail::kMaxPieces];
  detail::Piece pu[detail::kMaxPieces];
  const int nv = detail::pieces(v - hv, v + hv, cell_v, iv, mortar, pv);
  float sum = 0.0F, area = 0.0F;
  for (int a = 0; a < nv; ++a) {
    const float shift = (pv[a].cell & 1) != 0 ? row_shift * cell_u : 0.0F;
    const int nu = detail::pieces(u - hu - shift, u + hu - shift, cell_u, iu, mortar, pu);
    float row = 0.0F, row_length = 0.0F;
    for (int b = 0; b < nu; ++b) {
      const float g = (pv[a].mortar || pu[b].mortar) ? mortar_grey : cell_grey(pu[b].cell, pv[a].cell);
      row += g * pu[b].length;
      row_length += pu[b].length;
    }
    sum += row * pv[a].length;
    area += row_length * pv[a].length;
  }
  return shade * sum / area;
}

}  // namespace plv::render
