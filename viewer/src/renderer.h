// The renderer: owns every GPU object, uploads packs within a per-frame budget, and draws a
// frame: a depth prepass of opaque and cutout geometry (alpha test only); their shading with
// depth test EQUAL, so each visible fragment is shaded once; blended geometry; the sky, only
// where nothing is; the overlay. Draws
// are grouped per pack, geometry and material into multi-draw-indirect calls, so the number of
// draw calls does not grow with the number of trees.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <map>
#include <span>
#include <memory>
#include <string>
#include <vector>

#include "gl.h"
#include "loader.h"
#include "runtime/runtime.h"

namespace meadow::view {

// Mirrors MEADOW_FRAME_UNIFORMS (shaders/interface.h), std140.
struct FrameUniforms {
  glm::mat4 view_proj;
  glm::mat4 inv_view_proj;
  glm::vec4 camera_pos;
  glm::vec4 sun_dir;
  glm::vec4 sun_color;
  glm::vec4 ambient;
  glm::vec4 fog;
  glm::vec4 point_pos[8];
  glm::vec4 point_color[8];
  glm::ivec4 counts;
  glm::vec4 wind;
};

struct PointLight {
  glm::vec3 position;
  glm::vec3 color;  // times intensity
  float range;
};

struct FrameInput {
  glm::mat4 view, proj;
  glm::vec3 camera_position;
  float fov_y_radians = 1.0f;
  float time = 0;
  RenderMode mode = RenderMode::Solid;
  glm::vec3 sun_direction{0, -1, 0};  // the way sunlight travels
  glm::vec3 sun_color{1.0f};
  bool sun_up = true;
  glm::vec3 ambient{0.3f};
  float night = 0;  // 0 day .. 1 night, for the sky
  glm::vec3 fog_color{0.7f};
  float fog_density = 0;  // 0: off
  std::vector<PointLight> point_lights;
  glm::mat4 balloon_transform{1.0f};
  float wind_strength = 1.0f;
  std::vector<std::string> overlay_lines;  // empty: no overlay
};

struct FrameStats {
  uint64_t draw_calls = 0;
  uint64_t triangles = 0;
  uint64_t instances = 0;
  uint64_t culled = 0;  // batches and instances outside the view
  // Fragment shader invocations over the frame (pipeline statistics; 0 if unknown), and the
  // part of them in the depth prepass. What a driver counts differs: a GPU counts fragments
  // that reach the shader after the early depth test; llvmpipe counts every rasterized one.
  uint64_t fs_invocations = 0, fs_invocations_prepass = 0;
  // Fragments the lighting and sky shaders actually ran for (an atomic counter in them,
  // behind early fragment tests): the shading work, the same on every driver.
  uint64_t fragments_shaded = 0;
  double gpu_ms_prepass = 0, gpu_ms_sky = 0, gpu_ms_geometry = 0, gpu_ms_overlay = 0;
};

class Renderer {
 public:
  Renderer() = default;
  ~Renderer();

  // Compiles the programs and makes the render targets, with `samples` per pixel (0: 4 on a
  // GPU, 1 on a software renderer). False with a message on failure.
  bool init(int width, int height, int samples, std::string& error);
  int samples() const { return samples_; }
  void resize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  // Takes a loaded pack under `key` (its file name), replacing any pack of that key. Geometry
  // and tables are uploaded when this is called; texture mips are queued, small mips first.
  void set_pack(const std::string& key, std::unique_ptr<LoadedPack> pack);
  void remove_pack(const std::string& key);
  // Uploads queued texture mips until `budget` bytes are spent; returns the bytes uploaded.
  uint64_t upload(uint64_t budget);
  bool uploads_pending() const;
  uint64_t bytes_uploaded() const { return bytes_uploaded_; }
  bool has_pack(const std::string& key) const { return packs_.count(key) != 0; }
  // The pack held under `key`, for its tables; null when absent.
  const pack::Pack* pack_of(const std::string& key) const {
    auto it = packs_.find(key);
    return it == packs_.end() ? nullptr : &it->second.source->pack;
  }

  // Measure GPU time per pass and fragment counts (stalls the pipeline at the end of a frame).
  void set_measure(bool on) { measure_ = on; }

  void render(const FrameInput& in);
  const FrameStats& stats() const { return stats_; }

  // Shows the frame in the window's default framebuffer (no-op headless).
  void blit_to_default(int width, int height);
  // The last frame as sRGB RGBA8, top row first.
  std::vector<uint8_t> read_pixels() const;

  std::string gl_renderer() const;

 private:
  struct Geometry {
    gl::VertexArray vao;
    GLenum index_type = GL_UNSIGNED_SHORT;
  };
  struct GpuTexture {
    gl::Texture tex;
    pack::Texture info;
    int base_level = -1;  // finest mip uploaded so far; -1: none yet
  };
  struct GpuPack {
    std::unique_ptr<LoadedPack> source;
    pack::PackKind kind;
    std::map<uint32_t, gl::Buffer> buffers;     // by TOC chunk
    std::map<uint32_t, Geometry> geometries;    // by Indices chunk
    gl::Buffer batch_data;
    gl::Buffer material_data;
    GLsizeiptr material_stride = 0;
    std::vector<GpuTexture> textures;
    std::vector<bool> mesh_instanced;  // a mesh some instance places (not drawn by itself)
    // The pack's tables, looked up once (the frame loop reads them for every draw).
    std::span<const pack::Batch> batches;
    std::span<const pack::Mesh> meshes;
    std::span<const pack::Material> materials;
    std::span<const pack::Instance> instances;
    std::vector<float> textured;  // per material: 1 once its base texture has a mip, as last uploaded
  };
  struct MipJob {
    std::string pack;
    uint32_t texture;
    uint32_t mip;
    uint64_t bytes;
  };

  // The passes of a frame, each timed and its fragment shader invocations counted when
  // measuring.
  enum Pass { kPassOpaque, kPassPrepass, kPassCutout, kPassSky, kPassOverlay, kPassCount };
  void begin_pass(Pass pass);
  void end_pass();
  void draw_geometry(const FrameInput& in, const glm::mat4& view_proj);
  void draw_overlay(const std::vector<std::string>& lines);
  void upload_mip(GpuPack& p, uint32_t t, uint32_t mip);

  int width_ = 0, height_ = 0;
  gl::Program mesh_program_, depth_opaque_program_, depth_cutout_program_, depth_coverage_program_, sky_program_,
      overlay_program_;
  // The frame is drawn into fbo_ (colour_ and depth_). With multisampling those are
  // multisampled renderbuffers and the frame is resolved into resolved_ (resolve_fbo_);
  // without, resolved_ is colour_ itself.
  int samples_ = 1;
  gl::Framebuffer fbo_, resolve_fbo_;
  gl::Renderbuffer color_ms_, depth_ms_;
  gl::Texture color_, depth_;
  gl::Buffer frame_ubo_;
  gl::Buffer instances_, indirect_, overlay_vbo_;
  GLsizeiptr instances_cap_ = 0, indirect_cap_ = 0, overlay_cap_ = 0;
  gl::VertexArray empty_vao_, overlay_vao_;
  gl::Texture white_, black_cube_;
  std::array<gl::Query, kPassCount> timers_, fragment_queries_;
  gl::Buffer shaded_counter_;
  bool measure_ = false;
  bool have_pipeline_stats_ = false;
  GLint ubo_align_ = 256;
  float anisotropy_ = 1.0f;

  std::map<std::string, GpuPack> packs_;
  std::vector<MipJob> mip_jobs_;  // smallest first
  uint64_t bytes_uploaded_ = 0;
  FrameStats stats_;
};

}  // namespace meadow::view
