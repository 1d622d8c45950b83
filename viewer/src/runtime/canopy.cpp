#include "runtime/canopy.h"

#include <algorithm>

namespace meadow::view {

std::optional<Canopy> canopy_of(pack::PackKind kind, const pack::Batch& batch, pack::AlphaMode material_alpha) {
  if (kind != pack::PackKind::Trees || material_alpha != pack::AlphaMode::Cutout) return std::nullopt;
  const glm::vec3 lo(batch.bounds.min[0], batch.bounds.min[1], batch.bounds.min[2]);
  const glm::vec3 hi(batch.bounds.max[0], batch.bounds.max[1], batch.bounds.max[2]);
  const glm::vec3 half = 0.5f * (hi - lo);
  const float radius = std::max(half.x, half.z);
  // Also false for NaN bounds.
  if (!(radius > 0.0f) || !(half.y > 0.0f)) return std::nullopt;
  return Canopy{0.5f * (lo + hi), 1.0f / radius, 1.0f / half.y};
}

}  // namespace meadow::view
