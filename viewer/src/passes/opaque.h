// Opaque shading, with depth test EQUAL against the prepass and no depth writes: the lighting
// shader runs once for each visible fragment and never for a hidden one (it has no discard, so
// the test runs before it). Wireframe and points shade edges or corners instead (opaque.cpp).
#pragma once

#include "passes/pass.h"
#include "passes/scene_programs.h"
#include "runtime/runtime.h"

namespace meadow::view {

class OpaquePass {
 public:
  void run(PassContext& c, const ScenePrograms& programs, const DrawList& list, RenderMode mode);
};

}  // namespace meadow::view
