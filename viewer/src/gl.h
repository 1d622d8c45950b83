// The thin GL layer: RAII owners of GL objects and program building. Every GL object the
// viewer makes is one of these, owned by the renderer.
#pragma once

#include <glad/gl.h>

#include <string>
#include <utility>

#include "meadow/pack/format.h"
#include "runtime/pipeline_desc.h"

namespace meadow::view::gl {

template <void (*Delete)(GLuint)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }

 private:
  GLuint id_ = 0;
};

void delete_buffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_texture(GLuint id);
void delete_program(GLuint id);
void delete_framebuffer(GLuint id);
void delete_renderbuffer(GLuint id);
void delete_query(GLuint id);
void delete_sampler(GLuint id);

using Buffer = Handle<delete_buffer>;
using VertexArray = Handle<delete_vertex_array>;
using Texture = Handle<delete_texture>;
using Program = Handle<delete_program>;
using Framebuffer = Handle<delete_framebuffer>;
using Renderbuffer = Handle<delete_renderbuffer>;
using Query = Handle<delete_query>;
using Sampler = Handle<delete_sampler>;

Buffer make_buffer(GLsizeiptr size, const void* data, GLbitfield flags);
VertexArray make_vertex_array();
Texture make_texture(GLenum target);

// How a pack's texture format is stored and uploaded: `internal` for glTextureStorage2D (and
// the compressed uploads), `format` for plain texel uploads (type GL_UNSIGNED_BYTE).
struct TextureFormat {
  GLenum internal = GL_RGBA8;
  GLenum format = GL_RGBA;
  bool compressed = false;
};
TextureFormat texture_format(pack::TextureFormat f, bool srgb);

// An empty string when the context samples every format packs hold (S3TC with sRGB, RGTC);
// otherwise what it lacks.
std::string missing_texture_formats();
Framebuffer make_framebuffer();
Renderbuffer make_renderbuffer();
Query make_query(GLenum target);
// A sampler with these filters, wrapping both ways alike.
Sampler make_sampler(GLenum min_filter, GLenum mag_filter, GLenum wrap);
// A 32-bit float depth texture (2D, or a 2D array of `layers`) that shaders sample compared
// (sampler2DShadow, sampler2DArrayShadow: LEQUAL, bilinear, so one tap filters 2x2 texels),
// clamped at its edges: a shadow map or the like.
Texture make_compared_depth_texture(int size, int layers);
// A buffer of at least `need` bytes for data rewritten every frame: `buf` is replaced (its
// contents lost) when it is smaller, growing by doubling so that reallocations stay rare.
void ensure_stream_buffer(Buffer& buf, GLsizeiptr& capacity, GLsizeiptr need);

// Where a pass draws: a framebuffer (0: the window's) and the viewport over all of it.
struct Target {
  GLuint framebuffer = 0;
  int width = 0, height = 0;
  bool operator==(const Target&) const = default;
};

// What a pass clears of its target as it begins (GL clears through the write masks; the
// cache opens them for it).
struct Clear {
  bool color = false, depth = false;
  float color_value[4] = {0, 0, 0, 1};
  float depth_value = 1;
};

// A texture on a unit and the sampler it is read through (0: the texture's own parameters).
struct TextureBinding {
  GLuint unit = 0, texture = 0, sampler = 0;
};

// A sampler on a unit whose texture the draws choose (a material's base colour).
struct SamplerBinding {
  GLuint unit = 0, sampler = 0;
};

// The state of the context that passes set, as last applied: the pipeline, the target and
// the textures and samplers of each unit. Each call sets only what differs from it, so passes
// declare the whole state they need and never undo another pass's; nothing goes around it.
class StateCache {
 public:
  static constexpr GLuint kUnits = 16;

  void apply(const PipelineState& s);
  void bind(const Target& t);
  void clear(const Clear& c);
  void bind(const TextureBinding& b);
  void bind(const SamplerBinding& b);
  void bind_texture(GLuint unit, GLuint texture);
  // Forgets what it knew: the next call of each kind sets everything (after GL state was
  // changed behind its back).
  void invalidate();

 private:
  PipelineState current_;
  bool known_ = false;
  Target target_;
  bool target_known_ = false;
  struct Unit {
    GLuint texture = 0, sampler = 0;
    bool texture_known = false, sampler_known = false;
  };
  Unit units_[kUnits];
};

// A program's stages, as the build embedded them (shader_sources.h); `geometry` may be null.
// `defines` (#define lines) go after each stage's #version line, for a stage's variants.
struct ProgramStages {
  const char* vertex = nullptr;
  const char* geometry = nullptr;
  const char* fragment = nullptr;
  const char* defines = nullptr;
};
// Compiles and links; on failure returns an empty Program and the driver's log in `error`.
Program make_program(const ProgramStages& stages, const char* name, std::string& error);
Program make_program(const char* vertex_src, const char* fragment_src, const char* name, std::string& error);

// The first pending GL error as text, or empty.
std::string error_string();

}  // namespace meadow::view::gl
