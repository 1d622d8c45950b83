#include "passes/snow.h"

#include "interface.h"

#include "runtime/pipeline_desc.h"
#include "shader_sources.h"

namespace meadow::view {

bool SnowPass::init(std::string& error) {
  program_ = gl::make_program(shaders::snow_vert, shaders::snow_frag, "snow", error);
  return bool(program_);
}

void SnowPass::run(PassContext& c, uint32_t flakes) {
  c.begin(c.lit());
  c.state.apply(resolve({.depth_write = Switch::Off, .blend = BlendMode::Alpha, .cull = CullMode::None}));
  glUseProgram(program_.id());
  glBindVertexArray(c.empty_vao);
  glDrawArraysInstanced(GL_TRIANGLES, 0, 6, GLsizei(flakes));
  ++c.draw_calls;
}

}  // namespace meadow::view
