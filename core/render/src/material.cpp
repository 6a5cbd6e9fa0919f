#include "plv/render/material.hpp"

#include <cmath>

namespace plv::render {

float Material::mean_grey() const {
  const float cells = (cell_u - mortar) * (cell_v - mortar) / (cell_u * cell_v);
  return shade * (cells * 0.5F * (lo + hi) + (1.0F - cells) * mortar_grey);
}

Material uniform_material(float grey) {
  Material m;
  m.pattern = Pattern::kChecker;
  m.lo = m.hi = m.mortar_grey = grey;
  m.cell_u = m.cell_v = 1e6F;
  return m;
}

}  // namespace plv::render
