#include "passes/sky.h"

#include "interface.h"

#include "runtime/pipeline_desc.h"
#include "shader_sources.h"

namespace meadow::view {

bool SkyPass::init(std::string& error) {
  program_ = gl::make_program(shaders::sky_vert, shaders::sky_frag, "sky", error);
  return bool(program_);
}

void SkyPass::run(PassContext& c) {
  c.begin(c.lit());
  c.state.apply(
      resolve({.depth_compare = DepthCompare::NearerOrEqual, .depth_write = Switch::Off, .cull = CullMode::None}));
  glUseProgram(program_.id());
  glBindVertexArray(c.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  ++c.draw_calls;
}

}  // namespace meadow::view
