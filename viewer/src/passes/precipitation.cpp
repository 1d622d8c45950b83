#include "passes/precipitation.h"

#include "interface.h"

#include "runtime/pipeline_desc.h"

namespace meadow::view {

bool PrecipitationPass::init(const char* vertex, const char* fragment, const char* name, std::string& error) {
  program_ = gl::make_program(vertex, fragment, name, error);
  return bool(program_);
}

void PrecipitationPass::run(PassContext& c, uint32_t count) {
  c.begin(c.lit());
  c.state.apply(resolve({.depth_write = Switch::Off, .blend = BlendMode::Alpha, .cull = CullMode::None}));
  glUseProgram(program_.id());
  glBindVertexArray(c.empty_vao);
  glDrawArraysInstanced(GL_TRIANGLES, 0, 6, GLsizei(count));
  ++c.draw_calls;
}

}  // namespace meadow::view
