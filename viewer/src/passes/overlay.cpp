#include "passes/overlay.h"

#include <stb_easy_font.h>

#include <algorithm>
#include <cstring>

#include "runtime/pipeline_desc.h"
#include "shader_sources.h"

namespace meadow::view {

namespace {

struct OverlayVertex {
  float x, y;
  uint8_t color[4];
};

}  // namespace

bool OverlayPass::init(std::string& error) {
  program_ = gl::make_program(shaders::overlay_vert, shaders::overlay_frag, "overlay", error);
  vao_ = gl::make_vertex_array();
  return bool(program_);
}

void OverlayPass::run(PassContext& c, const std::vector<std::string>& lines) {
  std::vector<OverlayVertex> verts;
  // A translucent panel behind the text; text scaled with the framebuffer, 1x to 2x.
  const float scale = std::clamp(float(c.width()) / 900.0f, 1.0f, 2.0f);
  size_t longest = 0;
  for (const auto& l : lines) longest = std::max(longest, l.size());
  const float pw = float(longest) * 6.0f * scale + 16, ph = float(lines.size()) * 12.0f * scale + 12;
  const uint8_t panel[4] = {10, 14, 20, 170};
  const OverlayVertex quad[6] = {{4, 4, {}}, {4 + pw, 4, {}}, {4 + pw, 4 + ph, {}},
                                 {4, 4, {}}, {4 + pw, 4 + ph, {}}, {4, 4 + ph, {}}};
  for (OverlayVertex v : quad) {
    std::memcpy(v.color, panel, 4);
    verts.push_back(v);
  }
  std::vector<char> buf(64 * 1024);
  for (size_t i = 0; i < lines.size(); ++i) {
    unsigned char color[4] = {235, 240, 230, 255};
    std::string text = lines[i];
    const int quads = stb_easy_font_print(0, 0, text.data(), color, buf.data(), int(buf.size()));
    for (int q = 0; q < quads; ++q) {
      struct EasyVertex {
        float x, y, z;
        uint8_t c[4];
      };
      const auto* v = reinterpret_cast<const EasyVertex*>(buf.data()) + q * 4;
      const int order[6] = {0, 1, 2, 0, 2, 3};
      for (int k : order) {
        OverlayVertex o{12 + v[k].x * scale, 10 + (float(i) * 12.0f + v[k].y) * scale, {}};
        std::memcpy(o.color, v[k].c, 4);
        verts.push_back(o);
      }
    }
  }
  const GLsizeiptr need = GLsizeiptr(verts.size() * sizeof(OverlayVertex));
  const GLuint old_vbo = vbo_.id();
  gl::ensure_stream_buffer(vbo_, cap_, need);
  if (vbo_.id() != old_vbo) {
    const GLuint vao = vao_.id();
    glVertexArrayVertexBuffer(vao, 0, vbo_.id(), 0, sizeof(OverlayVertex));
    glVertexArrayAttribFormat(vao, 0, 2, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribFormat(vao, 1, 4, GL_UNSIGNED_BYTE, GL_TRUE, offsetof(OverlayVertex, color));
    glVertexArrayAttribBinding(vao, 0, 0);
    glVertexArrayAttribBinding(vao, 1, 0);
    glEnableVertexArrayAttrib(vao, 0);
    glEnableVertexArrayAttrib(vao, 1);
  }
  glNamedBufferSubData(vbo_.id(), 0, need, verts.data());
  c.begin({c.camera, {}, {}, {}});
  c.state.apply(resolve({.depth_compare = DepthCompare::Off, .blend = BlendMode::Alpha, .cull = CullMode::None}));
  glUseProgram(program_.id());
  glUniform2f(glGetUniformLocation(program_.id(), "u_viewport"), float(c.width()), float(c.height()));
  glBindVertexArray(vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(verts.size()));
  ++c.draw_calls;
}

}  // namespace meadow::view
