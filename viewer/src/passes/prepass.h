// The depth prepass: the depth of everything that writes depth, drawn before any shading (see
// prepass.cpp), so that the shading passes run their lighting once for each visible fragment.
#pragma once

#include <string>

#include "passes/pass.h"
#include "passes/scene_programs.h"

namespace meadow::view {

class PrepassPass {
 public:
  bool init(std::string& error);
  // `solid`: the render mode is solid (wireframe and points draw cards whole); `samples`: per
  // pixel of the target.
  void run(PassContext& c, const ScenePrograms& programs, const DrawList& list, bool solid, int samples);

 private:
  gl::Sampler alpha_test_;  // trilinear, no anisotropy
};

}  // namespace meadow::view
