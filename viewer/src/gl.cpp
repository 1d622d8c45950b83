#include "gl.h"

#include <vector>

namespace meadow::view::gl {

void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
void delete_program(GLuint id) { glDeleteProgram(id); }
void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
void delete_renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
void delete_query(GLuint id) { glDeleteQueries(1, &id); }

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

namespace {
// A shader's or a program's info log (the driver's compile or link messages).
std::string info_log(GLuint id, PFNGLGETSHADERIVPROC get_iv, PFNGLGETSHADERINFOLOGPROC get_log) {
  GLint len = 0;
  get_iv(id, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(size_t(len) + 1);
  get_log(id, len, nullptr, log.data());
  return log.data();
}

GLuint compile(GLenum stage, const char* src, const char* name, std::string& error) {
  GLuint s = glCreateShader(stage);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    error = std::string(name) + (stage == GL_VERTEX_SHADER ? ".vert" : ".frag") + ": " +
            info_log(s, glGetShaderiv, glGetShaderInfoLog);
    glDeleteShader(s);
    return 0;
  }
  return s;
}
}  // namespace

Program make_program(const char* vs, const char* fs, const char* name, std::string& error) {
  GLuint v = compile(GL_VERTEX_SHADER, vs, name, error);
  if (!v) return {};
  GLuint f = compile(GL_FRAGMENT_SHADER, fs, name, error);
  if (!f) {
    glDeleteShader(v);
    return {};
  }
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    error = std::string(name) + ": link: " + info_log(p, glGetProgramiv, glGetProgramInfoLog);
    glDeleteProgram(p);
    return {};
  }
  return Program(p);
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
