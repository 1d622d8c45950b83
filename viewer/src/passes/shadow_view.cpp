#include "passes/shadow_view.h"

#include "interface.h"
#include "runtime/cascades.h"
#include "runtime/pipeline_desc.h"
#include "shader_sources.h"

namespace meadow::view {

bool ShadowViewPass::init(std::string& error) {
  program_ = gl::make_program(shaders::shadow_view_vert, shaders::shadow_view_frag, "shadow_view", error);
  return bool(program_);
}

void ShadowViewPass::run(PassContext& c, GLuint maps, GLuint values) {
  c.begin({c.camera, {}, {{MEADOW_TEX_SHADOW_VIEW, maps, values}}, {}});
  c.state.apply(resolve({.depth_compare = DepthCompare::Off, .cull = CullMode::None}));
  glUseProgram(program_.id());
  glUniform1f(glGetUniformLocation(program_.id(), "u_aspect"), float(c.width()) / float(c.height()));
  glBindVertexArray(c.empty_vao);
  glDrawArraysInstanced(GL_TRIANGLES, 0, 6, kCascades);
  ++c.draw_calls;
}

}  // namespace meadow::view
