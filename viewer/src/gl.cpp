#include "gl.h"

#include <algorithm>
#include <cassert>
#include <vector>

namespace meadow::view::gl {

void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
void delete_program(GLuint id) { glDeleteProgram(id); }
void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
void delete_renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
void delete_query(GLuint id) { glDeleteQueries(1, &id); }
void delete_sampler(GLuint id) { glDeleteSamplers(1, &id); }

Buffer make_buffer(GLsizeiptr size, const void* data, GLbitfield flags) {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  glNamedBufferStorage(id, size > 0 ? size : 1, data, flags);
  return Buffer(id);
}

VertexArray make_vertex_array() {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  return VertexArray(id);
}

TextureFormat texture_format(pack::TextureFormat f, bool srgb) {
  switch (f) {
    case pack::TextureFormat::RGBA8: return {GLenum(srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8), GL_RGBA, false};
    case pack::TextureFormat::RG8: return {GL_RG8, GL_RG, false};
    case pack::TextureFormat::R8: return {GL_R8, GL_RED, false};
    case pack::TextureFormat::BC1:
      return {GLenum(srgb ? GL_COMPRESSED_SRGB_S3TC_DXT1_EXT : GL_COMPRESSED_RGB_S3TC_DXT1_EXT), GL_RGB, true};
    case pack::TextureFormat::BC3:
      return {GLenum(srgb ? GL_COMPRESSED_SRGB_ALPHA_S3TC_DXT5_EXT : GL_COMPRESSED_RGBA_S3TC_DXT5_EXT), GL_RGBA, true};
    case pack::TextureFormat::BC4: return {GL_COMPRESSED_RED_RGTC1, GL_RED, true};
    case pack::TextureFormat::BC5: return {GL_COMPRESSED_RG_RGTC2, GL_RG, true};
  }
  return {};
}

std::string missing_texture_formats() {
  // RGTC is core since 3.0; S3TC and its sRGB forms are extensions every desktop driver has.
  std::string missing;
  if (!GLAD_GL_EXT_texture_compression_s3tc) missing += " GL_EXT_texture_compression_s3tc";
  if (!GLAD_GL_EXT_texture_sRGB) missing += " GL_EXT_texture_sRGB";
  return missing;
}

Texture make_texture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return Texture(id);
}

Framebuffer make_framebuffer() {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  return Framebuffer(id);
}

Renderbuffer make_renderbuffer() {
  GLuint id = 0;
  glCreateRenderbuffers(1, &id);
  return Renderbuffer(id);
}

Query make_query(GLenum) {
  // glGenQueries, not glCreateQueries: Mesa 22's glCreateQueries refuses the pipeline
  // statistics targets. The query object takes its target at its first glBeginQuery.
  GLuint id = 0;
  glGenQueries(1, &id);
  return Query(id);
}

Sampler make_sampler(GLenum min_filter, GLenum mag_filter, GLenum wrap) {
  GLuint id = 0;
  glCreateSamplers(1, &id);
  glSamplerParameteri(id, GL_TEXTURE_MIN_FILTER, GLint(min_filter));
  glSamplerParameteri(id, GL_TEXTURE_MAG_FILTER, GLint(mag_filter));
  glSamplerParameteri(id, GL_TEXTURE_WRAP_S, GLint(wrap));
  glSamplerParameteri(id, GL_TEXTURE_WRAP_T, GLint(wrap));
  return Sampler(id);
}

Texture make_compared_depth_texture(int size, int layers) {
  Texture t = make_texture(layers > 0 ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_2D);
  if (layers > 0) glTextureStorage3D(t.id(), 1, GL_DEPTH_COMPONENT32F, size, size, layers);
  else glTextureStorage2D(t.id(), 1, GL_DEPTH_COMPONENT32F, size, size);
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTextureParameteri(t.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  return t;
}

void ensure_stream_buffer(Buffer& buf, GLsizeiptr& capacity, GLsizeiptr need) {
  if (need <= capacity && buf) return;
  capacity = std::max<GLsizeiptr>({need, capacity * 2, 256});
  GLuint id = 0;
  glCreateBuffers(1, &id);
  glNamedBufferData(id, capacity, nullptr, GL_STREAM_DRAW);
  buf = Buffer(id);
}

namespace {
void enable(GLenum cap, bool on) {
  if (on) glEnable(cap);
  else glDisable(cap);
}

GLenum gl_depth_func(DepthFunc f) {
  switch (f) {
    case DepthFunc::Less: return GL_LESS;
    case DepthFunc::LessEqual: return GL_LEQUAL;
    case DepthFunc::Greater: return GL_GREATER;
    case DepthFunc::GreaterEqual: return GL_GEQUAL;
    case DepthFunc::Equal: return GL_EQUAL;
    case DepthFunc::Always: return GL_ALWAYS;
  }
  return GL_GREATER;
}
}  // namespace

void StateCache::apply(const PipelineState& s) {
  const bool all = !known_;
  const PipelineState& c = current_;
  if (all || s.depth_test != c.depth_test) enable(GL_DEPTH_TEST, s.depth_test);
  if (all || s.depth_func != c.depth_func) glDepthFunc(gl_depth_func(s.depth_func));
  if (all || s.depth_write != c.depth_write) glDepthMask(s.depth_write ? GL_TRUE : GL_FALSE);
  if (all || s.color_write != c.color_write) {
    const GLboolean w = s.color_write ? GL_TRUE : GL_FALSE;
    glColorMask(w, w, w, w);
  }
  if (all || s.blend != c.blend) {
    enable(GL_BLEND, s.blend != BlendMode::Off);
    switch (s.blend) {
      case BlendMode::Alpha: glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA); break;
      case BlendMode::Additive: glBlendFunc(GL_SRC_ALPHA, GL_ONE); break;
      case BlendMode::Premultiplied: glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA); break;
      default: break;
    }
  }
  if (all || s.cull != c.cull) {
    enable(GL_CULL_FACE, s.cull != CullMode::None);
    if (s.cull != CullMode::None) glCullFace(s.cull == CullMode::Front ? GL_FRONT : GL_BACK);
  }
  if (all || s.fill != c.fill) {
    glPolygonMode(GL_FRONT_AND_BACK, s.fill == FillMode::Lines ? GL_LINE : s.fill == FillMode::Points ? GL_POINT : GL_FILL);
    if (s.fill == FillMode::Points) glPointSize(2.0f);
  }
  if (all || s.alpha_to_coverage != c.alpha_to_coverage) enable(GL_SAMPLE_ALPHA_TO_COVERAGE, s.alpha_to_coverage);
  if (all || s.depth_clamp != c.depth_clamp) enable(GL_DEPTH_CLAMP, s.depth_clamp);
  if (all || s.slope_bias != c.slope_bias || s.constant_bias != c.constant_bias) {
    const bool offset = s.slope_bias != 0 || s.constant_bias != 0;
    enable(GL_POLYGON_OFFSET_FILL, offset);
    if (offset) glPolygonOffset(s.slope_bias, s.constant_bias);
  }
  if (all || s.front_clockwise != c.front_clockwise) glFrontFace(s.front_clockwise ? GL_CW : GL_CCW);
  if (all || s.clip_plane != c.clip_plane) enable(GL_CLIP_DISTANCE0, s.clip_plane);
  current_ = s;
  known_ = true;
}

void StateCache::bind(const Target& t) {
  if (target_known_ && t == target_) return;
  glBindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
  glViewport(0, 0, t.width, t.height);
  target_ = t;
  target_known_ = true;
}

void StateCache::clear(const Clear& c) {
  if (!c.color && !c.depth) return;
  PipelineState open = known_ ? current_ : PipelineState{};
  open.depth_write = open.depth_write || c.depth;
  open.color_write = open.color_write || c.color;
  apply(open);
  GLbitfield bits = 0;
  if (c.color) {
    glClearColor(c.color_value[0], c.color_value[1], c.color_value[2], c.color_value[3]);
    bits |= GL_COLOR_BUFFER_BIT;
  }
  if (c.depth) {
    glClearDepth(c.depth_value);
    bits |= GL_DEPTH_BUFFER_BIT;
  }
  glClear(bits);
}

void StateCache::bind_texture(GLuint unit, GLuint texture) {
  assert(unit < kUnits);
  Unit& u = units_[unit];
  if (u.texture_known && u.texture == texture) return;
  glBindTextureUnit(unit, texture);
  u.texture = texture;
  u.texture_known = true;
}

void StateCache::bind(const TextureBinding& b) {
  bind_texture(b.unit, b.texture);
  bind(SamplerBinding{b.unit, b.sampler});
}

void StateCache::bind(const SamplerBinding& b) {
  assert(b.unit < kUnits);
  Unit& u = units_[b.unit];
  if (u.sampler_known && u.sampler == b.sampler) return;
  glBindSampler(b.unit, b.sampler);
  u.sampler = b.sampler;
  u.sampler_known = true;
}

void StateCache::invalidate() {
  known_ = false;
  target_known_ = false;
  for (Unit& u : units_) u.texture_known = u.sampler_known = false;
}

namespace {
// A shader's or a program's info log (the driver's compile or link messages).
std::string info_log(GLuint id, PFNGLGETSHADERIVPROC get_iv, PFNGLGETSHADERINFOLOGPROC get_log) {
  GLint len = 0;
  get_iv(id, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(size_t(len) + 1);
  get_log(id, len, nullptr, log.data());
  return log.data();
}

GLuint compile(GLenum stage, const std::string& src, const char* name, std::string& error) {
  GLuint s = glCreateShader(stage);
  const char* text = src.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const char* ext = stage == GL_VERTEX_SHADER ? ".vert" : stage == GL_GEOMETRY_SHADER ? ".geom" : ".frag";
    error = std::string(name) + ext + ": " + info_log(s, glGetShaderiv, glGetShaderInfoLog);
    glDeleteShader(s);
    return 0;
  }
  return s;
}

// The stage's text with `defines` after its first line (the #version line, which must stay first).
std::string with_defines(const char* src, const char* defines) {
  std::string text = src;
  if (!defines || !*defines) return text;
  const size_t eol = text.find('\n');
  text.insert(eol == std::string::npos ? text.size() : eol + 1, defines);
  return text;
}
}  // namespace

Program make_program(const ProgramStages& stages, const char* name, std::string& error) {
  GLuint shaders[3] = {};
  const struct {
    GLenum stage;
    const char* src;
  } parts[] = {{GL_VERTEX_SHADER, stages.vertex}, {GL_GEOMETRY_SHADER, stages.geometry}, {GL_FRAGMENT_SHADER, stages.fragment}};
  auto release = [&] {
    for (GLuint s : shaders)
      if (s) glDeleteShader(s);
  };
  GLuint p = 0;
  for (size_t i = 0; i < 3; ++i) {
    if (!parts[i].src) continue;
    shaders[i] = compile(parts[i].stage, with_defines(parts[i].src, stages.defines), name, error);
    if (!shaders[i]) {
      release();
      return {};
    }
  }
  p = glCreateProgram();
  for (GLuint s : shaders)
    if (s) glAttachShader(p, s);
  glLinkProgram(p);
  release();
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    error = std::string(name) + ": link: " + info_log(p, glGetProgramiv, glGetProgramInfoLog);
    glDeleteProgram(p);
    return {};
  }
  return Program(p);
}

Program make_program(const char* vs, const char* fs, const char* name, std::string& error) {
  return make_program(ProgramStages{.vertex = vs, .fragment = fs}, name, error);
}

std::string error_string() {
  switch (glGetError()) {
    case GL_NO_ERROR: return {};
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "GL error";
  }
}

}  // namespace meadow::view::gl
