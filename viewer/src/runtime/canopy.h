// Which batches are a tree's crown, and the box that stands for its shape. Leaves deep in a crown
// are shaded by the leaves around them (mesh.vert's canopy_openness); the shadow maps are too
// coarse to do that. Without GL, so the rule is unit-tested.
#pragma once

#include <glm/glm.hpp>
#include <optional>

#include "meadow/pack/format.h"

namespace meadow::view {

struct Canopy {
  glm::vec3 center{0.0f};        // the crown's box, in the batch's model space
  float inv_radius = 0.0f;       // one over its larger horizontal half extent
  float inv_half_height = 0.0f;  // one over its vertical half extent
};

// A cutout batch (leaves, needles, a far form's card) of an instanced pack (trees) is a crown;
// trunks, the static scenery's cutouts (grass blades) and flat or empty boxes are not.
std::optional<Canopy> canopy_of(pack::PackKind kind, const pack::Batch& batch, pack::AlphaMode material_alpha);

}  // namespace meadow::view
