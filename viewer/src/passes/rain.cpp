#include "passes/rain.h"

#include "interface.h"

#include "runtime/pipeline_desc.h"
#include "shader_sources.h"

namespace meadow::view {

bool RainPass::init(std::string& error) {
  program_ = gl::make_program(shaders::rain_vert, shaders::rain_frag, "rain", error);
  return bool(program_);
}

void RainPass::run(PassContext& c, uint32_t drops) {
  c.begin(c.lit());
  c.state.apply(resolve({.depth_write = Switch::Off, .blend = BlendMode::Alpha, .cull = CullMode::None}));
  glUseProgram(program_.id());
  glBindVertexArray(c.empty_vao);
  glDrawArraysInstanced(GL_TRIANGLES, 0, 6, GLsizei(drops));
  ++c.draw_calls;
}

}  // namespace meadow::view
