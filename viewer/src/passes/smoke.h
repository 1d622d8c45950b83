// Smoke and fire (the scene's emitters: a chimney's smoke, a campfire's flames, sparks and
// smoke): one instanced draw of every particle of every emitter, each placed by its vertex
// shader as a function of the time and the wind (smoke.vert), blended over the scene (fire
// added to it), writing no depth. Soft: each particle fades where it meets the scene, read from
// a copy of the frame's depth the pass makes first (the frame's own may be multisampled, and a
// pass cannot read the depth it tests against). Not in the lake's reflection.
#pragma once

#include <span>
#include <string>

#include "passes/pass.h"
#include "runtime/frame_state.h"

namespace meadow::view {

class SmokePass {
 public:
  bool init(std::string& error);
  // The depth copy, as large as the frame.
  void resize(int width, int height);
  // Draws the particles of `emitters` (the first MEADOW_MAX_EMITTERS).
  void run(PassContext& c, std::span<const Emitter> emitters);

 private:
  gl::Program program_;
  gl::Texture depth_;
  gl::Framebuffer depth_fbo_;
  gl::Sampler depth_sampler_;
  int width_ = 0, height_ = 0;
};

}  // namespace meadow::view
