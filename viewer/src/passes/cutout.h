// Cutout shading (leaves, cards), as opaque: depth test EQUAL against the prepass, which decided
// their coverage; then blended geometry, tested against everything, writing no depth. Solid
// mode only (wireframe and points draw both in the opaque pass).
#pragma once

#include "passes/pass.h"
#include "passes/scene_programs.h"

namespace meadow::view {

class CutoutPass {
 public:
  void run(PassContext& c, const ScenePrograms& programs, const DrawList& list);
};

}  // namespace meadow::view
