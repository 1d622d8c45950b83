// What every pass draws with, handed to it by the renderer for each run: the pipeline-state
// cache (a pass states its whole pipeline through it, nothing around it), the frame's size, a
// vertex array without attributes for passes that make their own vertices, and the frame's
// draw-call count. A pass owns its programs and buffers, made by its init().
#pragma once

#include <cstdint>

#include "gl.h"

namespace meadow::view {

struct PassContext {
  gl::StateCache& state;
  int width = 0, height = 0;
  GLuint empty_vao = 0;
  uint64_t& draw_calls;
};

}  // namespace meadow::view
