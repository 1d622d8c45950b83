#include "passes/lightning.h"

#include <vector>

#include "interface.h"
#include "runtime/pipeline_desc.h"
#include "shader_sources.h"

namespace meadow::view {

namespace {
struct Vertex {
  glm::vec3 position;
  glm::vec2 across_glow;
};
}  // namespace

bool LightningPass::init(std::string& error) {
  program_ = gl::make_program(shaders::lightning_vert, shaders::lightning_frag, "lightning", error);
  vao_ = gl::make_vertex_array();
  glEnableVertexArrayAttrib(vao_.id(), 0);
  glVertexArrayAttribFormat(vao_.id(), 0, 3, GL_FLOAT, GL_FALSE, offsetof(Vertex, position));
  glVertexArrayAttribBinding(vao_.id(), 0, 0);
  glEnableVertexArrayAttrib(vao_.id(), 1);
  glVertexArrayAttribFormat(vao_.id(), 1, 2, GL_FLOAT, GL_FALSE, offsetof(Vertex, across_glow));
  glVertexArrayAttribBinding(vao_.id(), 1, 0);
  return bool(program_);
}

void LightningPass::run(PassContext& c, const Strike& strike, float age, const glm::vec3& eye, const glm::vec3& centre,
                        float pixel_angle) {
  const std::vector<BoltSegment> shape = bolt_shape(strike.bolt_seed, strike.ground(centre), kCloudBase);
  // It flickers with the flash, and dims as it goes.
  const float glow = 0.35f + 0.65f * flash_brightness(age) / std::max(flash_brightness(0.0f), 1e-3f);
  std::vector<Vertex> v;
  v.reserve(shape.size() * 6);
  for (const BoltSegment& s : shape) {
    const glm::vec3 mid = 0.5f * (s.a + s.b);
    // A channel of a metre or two, but never under about three pixels.
    const float width = std::max(1.5f * s.weight, 3.0f * pixel_angle * glm::length(mid - eye));
    glm::vec3 side = glm::cross(s.b - s.a, eye - mid);
    if (glm::dot(side, side) < 1e-8f) continue;
    side = glm::normalize(side) * (0.5f * width);
    const float g = glow * s.weight;
    const Vertex q[4] = {{s.a - side, {-1, g}}, {s.a + side, {1, g}}, {s.b + side, {1, g}}, {s.b - side, {-1, g}}};
    for (int i : {0, 1, 2, 0, 2, 3}) v.push_back(q[i]);
  }
  if (v.empty()) return;
  gl::ensure_stream_buffer(vertices_, capacity_, GLsizeiptr(v.size() * sizeof(Vertex)));
  glNamedBufferSubData(vertices_.id(), 0, GLsizeiptr(v.size() * sizeof(Vertex)), v.data());
  c.begin(c.lit());
  c.state.apply(resolve({.depth_write = Switch::Off, .blend = BlendMode::Additive, .cull = CullMode::None}));
  glUseProgram(program_.id());
  glBindVertexArray(vao_.id());
  glVertexArrayVertexBuffer(vao_.id(), 0, vertices_.id(), 0, sizeof(Vertex));
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(v.size()));
  ++c.draw_calls;
}

}  // namespace meadow::view
