// What every pass draws with, handed to it by the renderer for each run: the pipeline-state
// cache (a pass states its whole pipeline through it, nothing around it), the drawer of draw
// lists, the frame's size, a vertex array without attributes for passes that make their own
// vertices, and the frame's draw-call count. A pass owns its programs and buffers, made by its
// init() (the scene's programs, which several passes run, are shared: scene_programs.h).
#pragma once

#include <cstdint>

#include <optional>

#include "gl.h"
#include "passes/groups.h"

namespace meadow::view {

struct PassContext {
  gl::StateCache& state;
  GroupDrawer& groups;
  int width = 0, height = 0;
  GLuint empty_vao = 0;
  uint64_t& draw_calls;

  // Draws `list`'s groups of one alpha mode (all when `only` is empty) with `program`.
  void draw(const DrawList& list, std::optional<pack::AlphaMode> only, GLuint program, const PipelineDesc& desc,
            uint64_t settle_every = GroupDrawer::kSettleTriangles) {
    groups.draw(state, draw_calls, list, only, program, desc, settle_every);
  }
};

}  // namespace meadow::view
