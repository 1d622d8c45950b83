#include "passes/smoke.h"

#include <algorithm>
#include <vector>

#include "interface.h"
#include "runtime/pipeline_desc.h"
#include "shader_sources.h"

namespace meadow::view {

bool SmokePass::init(std::string& error) {
  program_ = gl::make_program(shaders::smoke_vert, shaders::smoke_frag, "smoke", error);
  depth_sampler_ = gl::make_sampler(GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE);
  glSamplerParameteri(depth_sampler_.id(), GL_TEXTURE_COMPARE_MODE, GL_NONE);
  return bool(program_);
}

void SmokePass::resize(int width, int height) {
  width_ = width;
  height_ = height;
  depth_ = gl::make_texture(GL_TEXTURE_2D);
  glTextureStorage2D(depth_.id(), 1, GL_DEPTH_COMPONENT32F, width, height);
  depth_fbo_ = gl::make_framebuffer();
  glNamedFramebufferTexture(depth_fbo_.id(), GL_DEPTH_ATTACHMENT, depth_.id(), 0);
}

void SmokePass::run(PassContext& c, std::span<const Emitter> emitters) {
  const size_t count = std::min<size_t>(emitters.size(), MEADOW_MAX_EMITTERS);
  if (count == 0) return;
  // The frame's depth so far, one sample a pixel (a multisampled frame's is resolved to one of
  // its samples: the soft fade is metres wide, a sample's edge does not show in it).
  glBlitNamedFramebuffer(c.camera.framebuffer, depth_fbo_.id(), 0, 0, width_, height_, 0, 0, width_, height_,
                         GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  std::vector<glm::vec4> packed(2 * count);
  for (size_t i = 0; i < count; ++i) {
    const Emitter& e = emitters[i];
    packed[2 * i] = glm::vec4(e.position, e.kind == pack::EmitterKind::Fire ? 1.0f : 0.0f);
    packed[2 * i + 1] = glm::vec4(e.rate, e.size, 0.0f, 0.0f);
  }
  glProgramUniform4fv(program_.id(), MEADOW_LOC_EMITTERS, GLsizei(packed.size()), &packed[0].x);
  glProgramUniform1i(program_.id(), MEADOW_LOC_EMITTER_COUNT, GLint(count));
  c.begin(c.lit({{MEADOW_TEX_SCENE_DEPTH, depth_.id(), depth_sampler_.id()}}));
  c.state.apply(resolve({.depth_write = Switch::Off, .blend = BlendMode::Premultiplied, .cull = CullMode::None}));
  glUseProgram(program_.id());
  glBindVertexArray(c.empty_vao);
  glDrawArraysInstanced(GL_TRIANGLES, 0, 6, GLsizei(count * MEADOW_EMITTER_SLOTS));
  ++c.draw_calls;
}

}  // namespace meadow::view
