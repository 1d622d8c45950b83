#include "renderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "runtime/canopy.h"
#include "shader_sources.h"

static_assert(meadow::view::kCascades == MEADOW_CASCADES, "runtime/cascades.h and shaders/interface.h agree");
static_assert(meadow::view::kLampShadows == MEADOW_LAMP_SHADOWS && meadow::view::kMaxLamps == MEADOW_MAX_POINT_LIGHTS &&
                  meadow::view::kLampFixture == float(MEADOW_LAMP_FIXTURE),
              "runtime/lamp_shadows.h and shaders/interface.h agree");

namespace meadow::view {

Renderer::~Renderer() = default;

namespace {
void GLAD_API_PTR debug_message(GLenum, GLenum type, GLuint, GLenum severity, GLsizei, const GLchar* message, const void*) {
  if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
  std::fprintf(stderr, "GL %s: %s\n", type == GL_DEBUG_TYPE_ERROR ? "error" : "message", message);
}
}  // namespace

// The programs, the passes' own included; false with a message when one does not build or
// a block shared with GLSL (Frame, Material, Batch) is laid out differently there.
bool Renderer::compile_programs(std::string& error) {
  if (!programs_.init(error) || !prepass_.init(error)) return false;
  if (!sky_.init(error) || !rain_.init(shaders::rain_vert, shaders::rain_frag, "rain", error) ||
      !snow_.init(shaders::snow_vert, shaders::snow_frag, "snow", error) || !lightning_.init(error) || !smoke_.init(error) || !shadow_view_.init(error) || !overlay_.init(error)) return false;

  GLint block = glGetUniformBlockIndex(programs_.mesh.id(), "Frame");
  GLint block_size = 0;
  glGetActiveUniformBlockiv(programs_.mesh.id(), GLuint(block), GL_UNIFORM_BLOCK_DATA_SIZE, &block_size);
  if (block_size != GLint(sizeof(FrameUniforms))) {
    error = "Frame uniform block is " + std::to_string(block_size) + " bytes in GLSL but " +
            std::to_string(sizeof(FrameUniforms)) + " in C++";
    return false;
  }
  return check_block_layouts(programs_.mesh.id(), error);
}

// The frame's buffers, and the stand-in textures for what has not arrived: white (no texture,
// no forest shade) and a black cube (no sky).
void Renderer::make_frame_objects() {
  frame_ubo_ = gl::make_buffer(sizeof(FrameUniforms), nullptr, GL_DYNAMIC_STORAGE_BIT);
  empty_vao_ = gl::make_vertex_array();
  const GLuint zero = 0;
  shaded_counter_ = gl::make_buffer(sizeof zero, &zero, GL_DYNAMIC_STORAGE_BIT);

  white_ = gl::make_texture(GL_TEXTURE_2D);
  glTextureStorage2D(white_.id(), 1, GL_RGBA8, 1, 1);
  const uint8_t px[4] = {255, 255, 255, 255};
  glTextureSubImage2D(white_.id(), 0, 0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, px);
  black_cube_ = gl::make_texture(GL_TEXTURE_CUBE_MAP);
  glTextureStorage2D(black_cube_.id(), 1, GL_RGBA8, 1, 1);
  const uint8_t blk[4] = {0, 0, 0, 255};
  for (int f = 0; f < 6; ++f) glTextureSubImage3D(black_cube_.id(), 0, 0, 0, f, 1, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, blk);
}

bool Renderer::init(int width, int height, const RendererSettings& settings, std::string& error) {
  // An error left by context creation or the loader is not ours to report.
  while (glGetError() != GL_NO_ERROR) {
  }
  // MEADOW_GL_DEBUG=1 prints the driver's own explanation of every GL error.
  if (std::getenv("MEADOW_GL_DEBUG")) {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(debug_message, nullptr);
  }
  // Clip space z runs 0..w and becomes depth as it is, not 0.5 z + 0.5: with the camera's
  // reversed projection (near 1, far 0) the float depth buffer's precision, densest near 0,
  // then lands on the far distances, where a standard projection runs out of it, and no
  // 1 - small loses it on the way. Every projection here is built for this (the "ZO" ones).
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  // Every colour target holds sRGB: shaders write linear colour, stored encoded.
  glEnable(GL_FRAMEBUFFER_SRGB);
  if (!compile_programs(error)) return false;
  glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &ubo_align_);
  if (GLAD_GL_EXT_texture_filter_anisotropic || GLAD_GL_ARB_texture_filter_anisotropic) {
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &anisotropy_);
    anisotropy_ = std::min(anisotropy_, 8.0f);
  }
  have_pipeline_stats_ = GLAD_GL_ARB_pipeline_statistics_query;
  // Texel rows in packs are tightly packed: an R8 mip 2 texels wide has 2-byte rows.
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (const std::string missing = gl::missing_texture_formats(); !missing.empty()) {
    error = "the GL context cannot sample the packs' block-compressed textures; it lacks" + missing;
    return false;
  }

  make_frame_objects();

  // Software renderers shade every sample's coverage and every shadow texel on the CPU: "auto"
  // gives them one sample per pixel and smaller shadow maps.
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string name = r ? r : "";
  software_ = name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos ||
              name.find("swrast") != std::string::npos;
  groups_.init(software_, white_.id());
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(settings.samples > 0 ? settings.samples : software_ ? 1 : 4, 1, std::max(1, int(max_samples)));
  // A software renderer filters trilinearly. llvmpipe's anisotropic filter (Mesa 22.3) can cost
  // a hundred times the rest of the frame, whatever the anisotropy allowed: into a multisampled
  // target the default view at 640x360 and 4 samples took 51 s a frame with it, 2.4 s without
  // (and looked the same: SSIM against Blender's render 0.834 and 0.833); single-sampled, the
  // hills' texture seen from 40 m up over the valley took 4.8 s of a 160x90 frame, at any
  // anisotropy from 2 to 8, and 0.05 s without it.
  if (software_) anisotropy_ = 1.0f;
  packs_.init(ubo_align_, anisotropy_, settings.thinning, software_);

  seed_ = settings.seed;
  reflections_ = settings.reflections;
  smoke_on_ = settings.smoke;
  // Depth textures are compared when sampled; this sampler reads their depths as values (the M
  // view, the rain's heights).
  depth_value_sampler_ = gl::make_sampler(GL_NEAREST, GL_NEAREST, GL_CLAMP_TO_EDGE);
  glSamplerParameteri(depth_value_sampler_.id(), GL_TEXTURE_COMPARE_MODE, GL_NONE);
  if (!sky_occluder_.init(error)) return false;
  view_ubo_ = gl::make_buffer(GLsizeiptr(kViewCount) * view_stride(), nullptr, GL_DYNAMIC_STORAGE_BIT);
  GLint max_texture = 1024;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture);
  // "auto" (runtime/cascades.h), from the starting size.
  const int auto_shadow = auto_shadow_size(software_, width, height);
  shadows_.init(std::min(settings.shadow_size >= 0 ? settings.shadow_size : auto_shadow, int(max_texture)));
  // A lamp's range is a dozen metres: 256 texels a face are 4 to 8 cm there; a GPU draws twice
  // as fine.
  if (!lamp_shadows_.init(settings.lamp_shadows ? (software_ ? 256 : 512) : 0, error)) return false;
  resize(width, height);
  const std::string e = gl::error_string();
  if (!e.empty()) {
    error = "GL error during set-up: " + e;
    return false;
  }
  return true;
}

void Renderer::resize(int width, int height) {
  width_ = std::max(1, width);
  height_ = std::max(1, height);
  reflection_.resize(width_, height_);
  smoke_.resize(width_, height_);
  color_ = gl::make_texture(GL_TEXTURE_2D);
  glTextureStorage2D(color_.id(), 1, GL_SRGB8_ALPHA8, width_, height_);
  fbo_ = gl::make_framebuffer();
  if (samples_ > 1) {
    color_ms_ = gl::make_renderbuffer();
    glNamedRenderbufferStorageMultisample(color_ms_.id(), samples_, GL_SRGB8_ALPHA8, width_, height_);
    depth_ms_ = gl::make_renderbuffer();
    glNamedRenderbufferStorageMultisample(depth_ms_.id(), samples_, GL_DEPTH_COMPONENT32F, width_, height_);
    glNamedFramebufferRenderbuffer(fbo_.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_ms_.id());
    glNamedFramebufferRenderbuffer(fbo_.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_ms_.id());
    resolve_fbo_ = gl::make_framebuffer();
    glNamedFramebufferTexture(resolve_fbo_.id(), GL_COLOR_ATTACHMENT0, color_.id(), 0);
    depth_ = gl::Texture();
  } else {
    depth_ = gl::make_texture(GL_TEXTURE_2D);
    glTextureStorage2D(depth_.id(), 1, GL_DEPTH_COMPONENT32F, width_, height_);
    glNamedFramebufferTexture(fbo_.id(), GL_COLOR_ATTACHMENT0, color_.id(), 0);
    glNamedFramebufferTexture(fbo_.id(), GL_DEPTH_ATTACHMENT, depth_.id(), 0);
    color_ms_ = gl::Renderbuffer();
    depth_ms_ = gl::Renderbuffer();
    resolve_fbo_ = gl::Framebuffer();
  }
}

void Renderer::update_forest_shade() {
  std::vector<Crown> crowns;
  for (const auto& [key, p] : packs_.all()) {
    const std::vector<Crown> c = crowns_of(p.kind, p.instances, p.meshes, p.batches, p.materials);
    crowns.insert(crowns.end(), c.begin(), c.end());
  }
  const ForestShade s = forest_shade(crowns);
  forest_shade_ = gl::Texture{};
  forest_corner_ = forest_inv_extent_ = glm::vec2(0.0f);
  if (s.empty()) return;
  forest_shade_ = gl::make_texture(GL_TEXTURE_2D);
  glTextureStorage2D(forest_shade_.id(), 1, GL_RGB16F, s.width, s.height);
  glTextureSubImage2D(forest_shade_.id(), 0, 0, 0, s.width, s.height, GL_RGB, GL_FLOAT, s.texels.data());
  glTextureParameteri(forest_shade_.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(forest_shade_.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(forest_shade_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(forest_shade_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  forest_corner_ = s.origin;
  forest_inv_extent_ = glm::vec2(1.0f / (float(s.width) * s.cell), 1.0f / (float(s.height) * s.cell));
}

void Renderer::set_pack(const std::string& key, std::unique_ptr<LoadedPack> loaded) {
  remove_pack(key);
  const bool trees = loaded->pack.kind() == pack::PackKind::Trees;
  packs_.set(key, std::move(loaded));
  if (trees) update_forest_shade();
  reflection_.update(packs_.all());
}

void Renderer::remove_pack(const std::string& key) {
  // What casts shadows changed, and what covers the ground if the pack is static.
  shadows_.invalidate();
  lamp_shadows_.invalidate(true);
  const std::optional<pack::PackKind> kind = packs_.remove(key);
  if (kind == pack::PackKind::Static || kind == pack::PackKind::Model) sky_occluder_.invalidate();
  if (kind == pack::PackKind::Trees) update_forest_shade();
  reflection_.update(packs_.all());
}

void Renderer::clear_packs() {
  for (const std::string& key : packs_.keys()) remove_pack(key);
}

uint64_t Renderer::upload(uint64_t budget) {
  const uint64_t spent = packs_.upload(budget);
  // Cutout casters test their texture's alpha: maps drawn before a finer mip arrived are stale.
  if (spent > 0) {
    shadows_.invalidate();
    lamp_shadows_.invalidate(false);
    sky_occluder_.invalidate();
  }
  return spent;
}

// ---- The frame -------------------------------------------------------------------------------

// What the frame's passes need before any runs: the camera's draw list (and its counts for
// the stats), the shadow cascades' plan, the sky occluder's place and the frame's uniforms.
void Renderer::fit(const FrameInput& in) {
  DrawView view;
  view.view_proj = in.proj * in.view;
  view.eye = in.camera_position;
  view.fov_y_radians = in.fov_y_radians;
  view.rigs = in.rig_transforms;
  view.wind = in.world.wind_strength;
  camera_list_.gather(packs_.all(), view);
  const DrawCounts& counts = camera_list_.counts();
  stats_.triangles = counts.triangles;
  stats_.instances = counts.instances;
  stats_.culled = counts.culled;
  stats_.thinned = counts.thinned;
  stats_.instance_lods = counts.instance_lods;
  shadows_on_ = fit_shadows(in);
  sky_occluder_on_ = sky_occluder_.fit(packs_.all(), in.camera_position, in.world.rain_radius, in.fov_y_radians);
  if (sky_occluder_on_ && sky_occluder_.redraw())
    write_view(kViewSky, sky_occluder_.view_proj(), in.camera_position);
  // The mirror is drawn only as solid: wireframe and points show the triangles, not the light.
  reflection_on_ = reflections_ && in.mode == RenderMode::Solid && reflection_.fit(packs_.all(), view);
  if (reflection_on_) {
    const glm::vec4 plane = reflection_.clip_plane();
    write_view(kViewReflection, reflection_.view_proj(), reflection_.eye(), &plane);
  }
  fit_lamp_shadows(in, view.view_proj);
  write_frame_uniforms(in);
  write_view(kViewCamera, view.view_proj, in.camera_position);
}

void Renderer::render(const FrameInput& in) {
  stats_ = FrameStats{};
  ran_order_.clear();
  // Between frames packs come and go and targets are remade; GL unbinds what it deletes, and
  // may give a new object a deleted one's name. So each frame's first pass sets everything.
  state_.invalidate();
  fit(in);

  // The textures the lit shaders read, for the passes that shade to declare.
  const gl::TextureBinding lighting[] = {
      {MEADOW_TEX_SHADOW, shadows_.maps(), 0},
      {MEADOW_TEX_SKY_OCCLUDER, sky_occluder_.texture(), 0},
      {MEADOW_TEX_SKY_HEIGHTS, sky_occluder_.texture(), depth_value_sampler_.id()},
      {MEADOW_TEX_FOREST_SHADE, forest_shade_.id() ? forest_shade_.id() : white_.id(), 0},
      {MEADOW_TEX_SKY_DAY, sky_day_, 0},
      {MEADOW_TEX_SKY_NIGHT, sky_night_, 0},
      {MEADOW_TEX_REFLECTION, reflection_on_ ? reflection_.texture() : white_.id(), 0},
      {MEADOW_TEX_LAMP_SHADOWS, lamp_shadows_.maps(), 0},
  };
  PassContext c{state_, groups_, {fbo_.id(), width_, height_}, lighting, empty_vao_.id(), stats_.draw_calls};
  if (measure_) {
    const GLuint zero = 0;
    glNamedBufferSubData(shaded_counter_.id(), 0, sizeof zero, &zero);
  }
  glBindBufferBase(GL_ATOMIC_COUNTER_BUFFER, MEADOW_ATOMIC_SHADED, shaded_counter_.id());

  // The frame, in order. The maps seen from elsewhere (the sun's cascades, the sky occluder)
  // come first, when due. Then every mode decides what is visible (prepass, which begins the
  // camera's frame), then shades exactly that with depth test EQUAL; wireframe and points light
  // only the visible triangles' edges or corners and give the rest of each a dim flat colour (a
  // hidden-line drawing at the cost of solid shading). The sky comes after the geometry, so it
  // is shaded only where nothing covers it; smoke and fire, rain, the shadow view (M), the overlay
  // (H) and the window's panel (F1) last.
  // `picture`: the pass draws the picture's surfaces, whose fragments --stats counts.
  const bool solid = in.mode == RenderMode::Solid;
  const struct {
    const char* name;
    bool picture, runs;
    std::function<void()> run;
  } frame[] = {
      {"shadow", false, shadows_on_,
       [&] { shadows_.run(c, programs_, [&](int k) { bind_view(kViewCascade0 + k); }); }},
      {"lamp_shadow", false, lamp_shadows_.any_due(),
       [&] { lamp_shadows_.run(c, programs_, [&](int k, int f) { bind_view(kViewLamp0 + 6 * k + f); }); }},
      {"sky_occluder", false, sky_occluder_on_ && sky_occluder_.redraw(),
       [&] {
         bind_view(kViewSky);
         sky_occluder_.run(c, programs_);
       }},
      {"reflection", false, reflection_on_, [&] { draw_reflection(c); }},
      {"prepass", true, true,
       [&] {
         bind_view(kViewCamera);
         prepass_.run(c, programs_, camera_list_, solid, samples_);
       }},
      {"opaque", true, true, [&] { opaque_.run(c, programs_, camera_list_, in.mode); }},
      {"cutout", true, solid, [&] { cutout_.run(c, programs_, camera_list_); }},
      {"sky", true, true, [&] { sky_.run(c); }},
      {"lightning", false, in.world.bolt.has_value() && solid,
       [&] { lightning_.run(c, *in.world.bolt, in.world.bolt_age, in.camera_position, in.camera_position, in.pixel_angle); }},
      {"smoke", false, smoke_on_ && !in.world.emitters.empty() && solid, [&] { smoke_.run(c, in.world.emitters); }},
      {"rain", false, in.world.rain_drops > 0 && solid, [&] { rain_.run(c, in.world.rain_drops); }},
      {"snow", false, in.world.snow_flakes > 0 && solid, [&] { snow_.run(c, in.world.snow_flakes); }},
      {"shadow_view", false, in.shadow_view && shadows_.size() > 0,
       [&] { shadow_view_.run(c, shadows_.maps(), depth_value_sampler_.id()); }},
      {"overlay", false, !in.overlay_lines.empty(), [&] { overlay_.run(c, in.overlay_lines); }},
      {"panel", false, in.panel != nullptr, [&] { panel_.run(c, in.panel); }},
  };
  for (const auto& p : frame)
    if (p.runs) pass(p.name, p.picture, p.run);

  if (samples_ > 1)
    glBlitNamedFramebuffer(fbo_.id(), resolve_fbo_.id(), 0, 0, width_, height_, 0, 0, width_, height_,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
  if (measure_) collect_pass_stats();
  ++frame_;
}

// The mirror's view, drawn by the camera's own passes into the reflection's target: solid,
// single-sampled. It reads the frame's textures but its own, which it is drawing.
void Renderer::draw_reflection(const PassContext& c) {
  std::vector<gl::TextureBinding> textures(c.lighting.begin(), c.lighting.end());
  for (gl::TextureBinding& t : textures)
    if (t.unit == MEADOW_TEX_REFLECTION) t.texture = white_.id();
  PassContext mirror = c.for_view(reflection_.target(), textures, true);
  bind_view(kViewReflection);
  prepass_.run(mirror, programs_, reflection_.list(), true, 1);
  opaque_.run(mirror, programs_, reflection_.list(), RenderMode::Solid);
  cutout_.run(mirror, programs_, reflection_.list());
  sky_.run(mirror);
  reflection_.finish();
}

// The frame block's sky occluder, rain, sky light and forest shade.
void Renderer::write_sky_and_rain(FrameUniforms& u, const FrameState& w, const glm::mat4& to_texture) const {
  u.sky_occluder_drawn = sky_occluder_on_ ? 1 : 0;
  u.sky_matrix = to_texture * sky_occluder_.view_proj();
  u.sky_occluder_top = sky_occluder_.top();
  u.sky_occluder_range = sky_occluder_.range();
  u.sky_occluder_half = sky_occluder_.half();
  u.rain_drops = float(w.rain_drops);
  u.rain_speed = w.rain_speed;
  u.rain_radius = w.rain_radius;
  u.rain_seed = float(seed_ % 65536u);
  u.rain_column = std::clamp(w.rain_radius, 12.0f, 30.0f);
  u.rain_streak = 1.0f / 30.0f;
  u.overcast = w.overcast;
  u.snow_flakes = float(w.snow_flakes);
  u.snow_speed = w.snow_speed;
  u.snow_cover = w.snow_cover;
  u.flash = w.flash;
  u.flash_direction = w.flash_direction;
  u.flash_color = w.flash_color;
  u.haze_inv_distance = w.haze_distance > 0 ? 1.0f / w.haze_distance : 0.0f;
  for (size_t i = 0; i < 9; ++i) u.sky_sh[i] = glm::vec4(w.sky.sh[i], 0);
  u.ground_bounce = w.ground_bounce;
  u.sky_light_valid = w.sky.valid ? 1 : 0;
  u.forest_corner = forest_corner_;
  u.forest_inv_extent = forest_inv_extent_;
  u.reflection_on = reflection_on_ ? 1 : 0;
  u.reflection_height = reflection_on_ ? reflection_.height() : 0.0f;
  u.reflection_lods = float(ReflectionPass::kLevels);
  u.reflection_uv = reflection_.uv_transform();
  u.reflection_uv_max = reflection_.uv_max();
}

void Renderer::write_frame_uniforms(const FrameInput& in) {
  const FrameState& w = in.world;
  FrameUniforms u{};
  u.view_proj = in.proj * in.view;
  u.inv_view_proj = glm::inverse(u.view_proj);
  u.camera_pos = in.camera_position;
  u.time = in.time;
  u.sun_dir = glm::normalize(w.light_direction);
  u.sun_up = w.light_up ? 1 : 0;
  u.sun_color = w.light_color;
  u.ambient = w.ambient;
  u.night = w.night;
  u.fog_color = w.fog_color;
  u.fog_density = w.fog_density;
  const size_t lights = std::min<size_t>(w.point_lights.size(), MEADOW_MAX_POINT_LIGHTS);
  for (size_t i = 0; i < lights; ++i) {
    u.point_lights[i].position = w.point_lights[i].position;
    u.point_lights[i].range = w.point_lights[i].range;
    // A fire's light flickers with it (and burns steadily where the fires are not drawn).
    u.point_lights[i].color = w.point_lights[i].color * (smoke_on_ ? flicker(w.point_lights[i], in.time) : 1.0f);
    u.point_lights[i].shadow_map = lamp_shadows_.layer_of(i);
  }
  u.lamp_shadow_texel = 1.0f / float(std::max(lamp_shadows_.size(), 1));
  u.point_light_count = int(lights);
  u.count_shaded = measure_ ? 1 : 0;
  u.wind_direction = w.wind_direction;
  u.wind_strength = w.wind_strength;
  u.camera_forward = glm::vec3(-in.view[0][2], -in.view[1][2], -in.view[2][2]);
  u.tree_shadow_distance = shadows_on_ ? ShadowsPass::kInstanceDistance : 0.0f;
  // Shadow maps are sampled in [0, 1]: clip space x and y scaled and shifted; z is already the
  // depth the map holds (clip z runs 0..1, glClipControl in init()).
  const glm::mat4 to_texture =
      glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, 0.5f, 0.0f)) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f, 0.5f, 1.0f));
  for (int c = 0; c < kCascades; ++c) {
    const Cascade& k = shadows_.cascades().cascades[size_t(c)];
    u.shadow_matrix[c] = to_texture * k.view_proj;
    u.cascade_end[c] = k.split_far;
    u.cascade_texel[c] = k.texel_world;
  }
  u.cascade_band = kCascadeBand;
  u.shadow_map_texel = shadows_.size() > 0 ? 1.0f / float(shadows_.size()) : 0.0f;
  u.fog_falloff = w.fog_height_falloff;
  u.fog_base = w.fog_base_height;
  u.fog_inscatter = w.fog_inscatter;
  u.fog_sky_distance = w.fog_sky_distance;
  u.wetness = w.wetness;
  u.exposure = w.exposure;
  u.pixel_angle = in.pixel_angle;
  write_sky_and_rain(u, w, to_texture);
  // The sky comes from the scene pack, when it has cubemaps and they have arrived.
  sky_day_ = sky_night_ = black_cube_.id();
  for (const auto& [key, p] : packs_.all()) {
    if (p.kind != pack::PackKind::Scene) continue;
    if (const pack::Sky* sky = p.source->pack.single<pack::Sky>()) {
      if (sky->day_cubemap != pack::kNone && p.textures[sky->day_cubemap].base_level >= 0) {
        sky_day_ = p.textures[sky->day_cubemap].tex.id();
        u.has_day_sky = 1;
      }
      if (sky->night_cubemap != pack::kNone && p.textures[sky->night_cubemap].base_level >= 0) {
        sky_night_ = p.textures[sky->night_cubemap].tex.id();
        u.has_night_sky = 1;
      }
    }
  }
  glNamedBufferSubData(frame_ubo_.id(), 0, sizeof u, &u);
  glBindBufferBase(GL_UNIFORM_BUFFER, MEADOW_UBO_FRAME, frame_ubo_.id());
}

GLsizeiptr Renderer::view_stride() const { return (GLsizeiptr(sizeof(PassUniforms)) + ubo_align_ - 1) / ubo_align_ * ubo_align_; }

void Renderer::write_view(int slot, const glm::mat4& view_proj, const glm::vec3& eye, const glm::vec4* mirror_plane,
                          float lamp_range) {
  PassUniforms u{};
  u.pass_view_proj = view_proj;
  u.pass_inv_view_proj = glm::inverse(view_proj);
  u.pass_eye = eye;
  u.pass_mirror = mirror_plane ? 1 : 0;
  if (mirror_plane) u.pass_clip_plane = *mirror_plane;
  u.pass_lamp_range = lamp_range;
  glNamedBufferSubData(view_ubo_.id(), GLintptr(slot) * view_stride(), sizeof u, &u);
}

void Renderer::bind_view(int slot) {
  glBindBufferRange(GL_UNIFORM_BUFFER, MEADOW_UBO_PASS, view_ubo_.id(), GLintptr(slot) * view_stride(), sizeof(PassUniforms));
}

bool Renderer::fit_shadows(const FrameInput& in) {
  if (shadows_.size() <= 0 || !in.world.light_up) {
    shadows_.invalidate();
    return false;
  }
  ShadowFrame f;
  f.eye = in.camera_position;
  f.forward = glm::vec3(-in.view[0][2], -in.view[1][2], -in.view[2][2]);
  f.view = in.view;
  f.fov_y_radians = in.fov_y_radians;
  f.aspect = float(width_) / float(height_);
  f.near_plane = in.near_plane;
  f.light_direction = in.world.light_direction;
  if (!shadows_.fit(packs_.all(), f, frame_, in.camera_position, in.fov_y_radians, in.world.wind_strength, in.rig_transforms)) return false;
  for (int k = 0; k < kCascades; ++k)
    if (shadows_.due(k))
      write_view(kViewCascade0 + k, shadows_.cascades().cascades[size_t(k)].view_proj, in.camera_position);
  return true;
}

// The lamps that cast shadows this frame, and the views of the faces due.
void Renderer::fit_lamp_shadows(const FrameInput& in, const glm::mat4& camera) {
  // Lamps the lake mirrors are shadowed in its reflection too.
  std::vector<glm::mat4> views{camera};
  if (reflection_on_) views.push_back(reflection_.view_proj());
  lamp_shadows_.fit(packs_.all(), in.world.point_lights, views, in.camera_position, in.fov_y_radians,
                    in.world.wind_strength, in.rig_transforms, frame_);
  for (int k = 0; k < kLampShadows; ++k)
    if (lamp_shadows_.due(k))
      for (int f = 0; f < 6; ++f)
        write_view(kViewLamp0 + 6 * k + f, lamp_shadows_.face_view(k, f), lamp_shadows_.lamp_position(k), nullptr,
                   lamp_shadows_.lamp_range(k));
}

// ---- Pass timing -----------------------------------------------------------------------------

void Renderer::set_measure(bool on) {
  measure_ = on;
  if (!on) return;
  // llvmpipe reports the context's first time-elapsed query from a start of zero (the time
  // since boot). One query around a clear takes that first place, so the first frame's
  // shadow pass (often the only frame, headless) is timed like any other.
  gl::Query warm = gl::make_query(GL_TIME_ELAPSED);
  state_.bind(gl::Target{fbo_.id(), width_, height_});
  glBeginQuery(GL_TIME_ELAPSED, warm.id());
  state_.clear({.color = true});
  glEndQuery(GL_TIME_ELAPSED);
  GLuint64 ns = 0;
  glGetQueryObjectui64v(warm.id(), GL_QUERY_RESULT, &ns);
}

template <class Body>
void Renderer::pass(const char* name, bool picture, Body&& body) {
  if (!measure_) {
    body();
    return;
  }
  auto it = std::find_if(pass_queries_.begin(), pass_queries_.end(), [&](const PassQueries& q) { return q.name == name; });
  if (it == pass_queries_.end()) {
    PassQueries q;
    q.name = name;
    q.timer = gl::make_query(GL_TIME_ELAPSED);
    if (have_pipeline_stats_) q.fragments = gl::make_query(GL_FRAGMENT_SHADER_INVOCATIONS_ARB);
    pass_queries_.push_back(std::move(q));
    it = pass_queries_.end() - 1;
  }
  it->picture = picture;
  ran_order_.push_back(size_t(it - pass_queries_.begin()));
  const auto start = std::chrono::steady_clock::now();
  const uint64_t draws_before = stats_.draw_calls;
  glBeginQuery(GL_TIME_ELAPSED, it->timer.id());
  if (have_pipeline_stats_) glBeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB, it->fragments.id());
  body();
  glEndQuery(GL_TIME_ELAPSED);
  if (have_pipeline_stats_) glEndQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB);
  it->cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  it->draw_calls = stats_.draw_calls - draws_before;
}

void Renderer::collect_pass_stats() {
  for (size_t index : ran_order_) {
    const PassQueries& q = pass_queries_[index];
    PassStats s;
    s.name = q.name;
    s.cpu_ms = q.cpu_ms;
    s.draw_calls = q.draw_calls;
    GLuint64 ns = 0;
    glGetQueryObjectui64v(q.timer.id(), GL_QUERY_RESULT, &ns);
    s.gpu_ms = double(ns) / 1e6;
    if (have_pipeline_stats_) glGetQueryObjectui64v(q.fragments.id(), GL_QUERY_RESULT, &s.fs_invocations);
    if (q.picture) stats_.fs_invocations += s.fs_invocations;
    if (q.name == "prepass") stats_.fs_invocations_prepass = s.fs_invocations;
    stats_.passes.push_back(std::move(s));
  }
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  GLuint shaded = 0;
  glGetNamedBufferSubData(shaded_counter_.id(), 0, sizeof shaded, &shaded);
  stats_.fragments_shaded = shaded;
}

void Renderer::blit_to_default(int width, int height) {
  glBlitNamedFramebuffer(samples_ > 1 ? resolve_fbo_.id() : fbo_.id(), 0, 0, 0, width_, height_, 0, 0, width, height,
                         GL_COLOR_BUFFER_BIT, GL_LINEAR);
}

std::vector<uint8_t> Renderer::read_pixels() const {
  std::vector<uint8_t> px(size_t(width_) * size_t(height_) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(color_.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(px.size()), px.data());
  // GL's first row is the bottom one.
  std::vector<uint8_t> flipped(px.size());
  const size_t row = size_t(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(&flipped[size_t(y) * row], &px[size_t(height_ - 1 - y) * row], row);
  return flipped;
}

std::string Renderer::gl_renderer() const {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + " / " + (v ? v : "?");
}

}  // namespace meadow::view
