// The renderer: owns every GPU object, uploads packs within a per-frame budget, and draws a
// frame as a list of passes (see render()). Each pass is one short function that declares its
// pipeline state as a PipelineDesc and draws a draw list gathered for its view; the state cache
// applies only what differs from the pass before. Passes are timed under their names, so a new
// pass needs no change to the stats.
#pragma once

#include <array>
#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "draw_list.h"
#include "interface.h"
#include "frame_stats.h"
#include "gl.h"
#include "gpu_packs.h"
#include "loader.h"
#include "passes/cutout.h"
#include "passes/groups.h"
#include "passes/lamp_shadows.h"
#include "passes/lightning.h"
#include "passes/opaque.h"
#include "passes/overlay.h"
#include "passes/panel.h"
#include "passes/prepass.h"
#include "passes/precipitation.h"
#include "passes/reflection.h"
#include "passes/scene_programs.h"
#include "passes/shadow_view.h"
#include "passes/shadows.h"
#include "passes/sky.h"
#include "passes/sky_occluder.h"
#include "passes/smoke.h"
#include "runtime/cascades.h"
#include "runtime/frame_state.h"
#include "runtime/runtime.h"
#include "shader_blocks.h"

namespace meadow::view {

struct RendererSettings {
  int samples = 0;       // per pixel; 0: 4 on a GPU, 1 on a software renderer
  uint32_t seed = 1;     // for random effects (rain)
  int shadow_size = -1;  // texels per side of each cascade; -1: 2048 on a GPU, 1024 on a
                         // software renderer; 0: no shadows
  bool reflections = true;  // the lake mirrors the world (passes/reflection.h)
  bool lamp_shadows = true;  // the lamps cast shadows (passes/lamp_shadows.h)
  bool smoke = true;        // the scene's emitters give off smoke and fire (passes/smoke.h)
  bool thinning = true;     // dense forests thin out with distance (runtime/thinning.h)
};

struct FrameInput {
  glm::mat4 view{1.0f}, proj{1.0f};
  glm::vec3 camera_position{0.0f};
  float fov_y_radians = 1.0f;
  float near_plane = 0.1f;
  float pixel_angle = 0.001f;  // radians per pixel, vertically
  bool shadow_view = false;    // M: show the cascades' depth maps
  float time = 0;
  RenderMode mode = RenderMode::Solid;
  FrameState world;  // light, sky, fog, weather
  std::vector<glm::mat4> rig_transforms;  // where each mesh of the balloon pack is (rig_transforms)
  std::vector<std::string> overlay_lines;  // empty: no overlay
  ImDrawData* panel = nullptr;  // the window's panel (F1, panel.h) this frame; null: none
};

class Renderer {
 public:
  Renderer() = default;
  ~Renderer();

  // Compiles the programs and makes the render targets. False with a message on failure.
  bool init(int width, int height, const RendererSettings& settings, std::string& error);
  int samples() const { return samples_; }
  int shadow_size() const { return shadows_.size(); }
  void resize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  // Takes a loaded pack under `key` (its file name), replacing any pack of that key. Geometry
  // and tables are uploaded when this is called; texture mips are queued, small mips first.
  void set_pack(const std::string& key, std::unique_ptr<LoadedPack> pack);
  void remove_pack(const std::string& key);
  void clear_packs();  // every pack (another scene is opened)
  // Uploads queued texture mips until `budget` bytes are spent; returns the bytes uploaded.
  uint64_t upload(uint64_t budget);
  bool uploads_pending() const { return packs_.uploads_pending(); }
  uint64_t bytes_uploaded() const { return packs_.bytes_uploaded(); }
  bool has_pack(const std::string& key) const { return packs_.find(key) != nullptr; }
  // The pack held under `key`, for its tables; null when absent.
  const pack::Pack* pack_of(const std::string& key) const {
    const GpuPack* p = packs_.find(key);
    return p ? &p->source->pack : nullptr;
  }

  // Measure GPU time per pass and fragment counts (stalls the pipeline at the end of a frame).
  void set_measure(bool on);
  // Called each time a software rasterizer has been waited for within a frame (every
  // kSettleTriangles or so): the viewer reads its window's events there, so that a long frame
  // does not leave a closed window unanswered. It must issue no GL calls.
  void set_on_settle(std::function<void()> f) { groups_.set_on_settle(std::move(f)); }

  void render(const FrameInput& in);
  const FrameStats& stats() const { return stats_; }

  // Shows the frame in the window's default framebuffer (no-op headless).
  void blit_to_default(int width, int height);
  // The last frame as sRGB RGBA8, top row first.
  std::vector<uint8_t> read_pixels() const;

  std::string gl_renderer() const;

 private:
  // Queries of one named pass, made the first time it runs.
  struct PassQueries {
    std::string name;
    bool picture = true;  // its fragments count in the frame's figures (not the overlay's)
    gl::Query timer, fragments;
    double cpu_ms = 0;
    uint64_t draw_calls = 0;
  };
  // Runs `body` as the pass `name`: timed, its fragments counted, when measuring.
  template <class Body>
  void pass(const char* name, bool picture, Body&& body);
  void collect_pass_stats();

  // Slots of the per-view uniform buffer (MEADOW_PASS_UNIFORMS).
  enum ViewSlot {
    kViewCamera,
    kViewSky,
    kViewReflection,
    kViewCascade0,
    kViewLamp0 = kViewCascade0 + kCascades,  // then each lamp layer's six faces
    kViewCount = kViewLamp0 + 6 * kLampShadows
  };
  void bind_view(int slot);
  // A view's uniforms into its slot: seen from `eye` (the camera's, for a map seen from
  // elsewhere: nothing there shades by it); the mirror's adds its plane.
  void write_view(int slot, const glm::mat4& view_proj, const glm::vec3& eye, const glm::vec4* mirror_plane = nullptr,
                  float lamp_range = 0);
  GLsizeiptr view_stride() const;
  // Fits the cascades to the camera and gathers their draw lists; false when no shadows are
  // drawn this frame.
  bool fit_shadows(const FrameInput& in);


  bool compile_programs(std::string& error);
  void make_frame_objects();
  void fit(const FrameInput& in);
  void draw_reflection(const PassContext& c);
  void write_frame_uniforms(const FrameInput& in);
  void write_sky_and_rain(FrameUniforms& u, const FrameState& w, const glm::mat4& to_texture) const;

  int width_ = 0, height_ = 0;
  ScenePrograms programs_;  // shared by every pass that draws the scene
  // The frame is drawn into fbo_ (colour_ and depth_). With multisampling those are
  // multisampled renderbuffers and the frame is resolved into resolved_ (resolve_fbo_);
  // without, resolved_ is colour_ itself.
  int samples_ = 1;
  bool software_ = false;  // the context rasterizes on the CPU (llvmpipe, softpipe)
  GroupDrawer groups_;  // every scene pass draws its lists through it
  gl::Framebuffer fbo_, resolve_fbo_;
  gl::Renderbuffer color_ms_, depth_ms_;
  gl::Texture color_, depth_;
  gl::Buffer frame_ubo_;
  gl::VertexArray empty_vao_;
  // The passes in rooms of their own (passes/).
  PrepassPass prepass_;
  OpaquePass opaque_;
  CutoutPass cutout_;
  SkyPass sky_;
  PrecipitationPass rain_, snow_;
  LightningPass lightning_;
  SmokePass smoke_;
  bool smoke_on_ = true;  // drawn at all (RendererSettings::smoke)
  ShadowViewPass shadow_view_;
  OverlayPass overlay_;
  PanelPass panel_;
  gl::Texture white_, black_cube_;
  GLuint sky_day_ = 0, sky_night_ = 0;  // this frame's cubemaps
  gl::Sampler depth_value_sampler_;
  gl::StateCache state_;
  DrawList camera_list_;
  gl::Buffer view_ubo_;  // kViewCount slots of ubo_align_ bytes
  ShadowsPass shadows_;  // the sun's cascades (passes/shadows.h)
  bool shadows_on_ = false;         // this frame
  LampShadowsPass lamp_shadows_;    // the lamps' cube maps (passes/lamp_shadows.h)
  void fit_lamp_shadows(const FrameInput& in, const glm::mat4& camera);
  uint64_t frame_ = 0;
  SkyOccluderPass sky_occluder_;  // what stops rain and the sky's light (passes/sky_occluder.h)
  bool sky_occluder_on_ = false;  // this frame
  ReflectionPass reflection_;     // the lake's mirror (passes/reflection.h)
  bool reflection_on_ = false;    // this frame
  bool reflections_ = true;       // drawn at all (RendererSettings::reflections)
  // The forest's shade over the ground (runtime/canopy.h), remade when a trees pack comes or
  // goes; forest_corner_ and forest_inv_extent_ place it for the frame block (zero: no forest).
  gl::Texture forest_shade_;
  glm::vec2 forest_corner_{0.0f}, forest_inv_extent_{0.0f};
  void update_forest_shade();
  uint32_t seed_ = 1;
  std::vector<PassQueries> pass_queries_;
  std::vector<size_t> ran_order_;  // this frame's passes, as indices into pass_queries_
  gl::Buffer shaded_counter_;
  bool measure_ = false;
  bool have_pipeline_stats_ = false;
  GLint ubo_align_ = 256;
  float anisotropy_ = 1.0f;

  GpuPacks packs_;
  FrameStats stats_;
};

}  // namespace meadow::view
