// What every pass draws with, handed to it by the renderer for each run: the state cache (a
// pass states its target, clears, textures and whole pipeline through it, nothing around it),
// the drawer of draw lists, the camera's target and the textures the lit shaders read, a
// vertex array without attributes for passes that make their own vertices, and the frame's
// draw-call count. A pass owns its programs, targets, buffers and samplers, made by its init()
// (the scene's programs, which several passes run, are shared: scene_programs.h).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "gl.h"
#include "passes/groups.h"

namespace meadow::view {

// What a pass draws into and reads, declared as it begins: its target and what it clears of
// it, the textures it reads (with their samplers), and the samplers it reads the draws'
// own textures through.
struct PassSetup {
  gl::Target target;
  gl::Clear clear;
  std::vector<gl::TextureBinding> textures;
  std::vector<gl::SamplerBinding> samplers;
};

struct PassContext {
  gl::StateCache& state;
  GroupDrawer& groups;
  gl::Target camera;  // the frame's colour and depth, as large as the frame
  // The frame's textures the lit shaders read (shadow maps, sky occluder, forest shade, the
  // sky's cubemaps), for the passes that shade to declare.
  std::span<const gl::TextureBinding> lighting;
  GLuint empty_vao = 0;
  uint64_t& draw_calls;
  // The view mirrors the world (the lake's reflection): its draws wind the other way round and
  // clip at the mirror's plane (PipelineDesc::mirrored).
  bool mirrored = false;

  int width() const { return camera.width; }
  int height() const { return camera.height; }

  // Applies a pass's setup through the state cache.
  void begin(const PassSetup& s) {
    state.bind(s.target);
    state.clear(s.clear);
    for (const gl::TextureBinding& t : s.textures) state.bind(t);
    for (const gl::SamplerBinding& t : s.samplers) state.bind(t);
  }
  // A camera pass's setup: the camera's target, the lighting textures and `more`.
  PassSetup lit(std::vector<gl::TextureBinding> more = {}, std::vector<gl::SamplerBinding> samplers = {}) const {
    PassSetup s{camera, {}, std::move(more), std::move(samplers)};
    s.textures.insert(s.textures.end(), lighting.begin(), lighting.end());
    return s;
  }

  // Draws `list`'s groups of one alpha mode (all when `only` is empty) with `program`.
  void draw(const DrawList& list, std::optional<pack::AlphaMode> only, GLuint program, const PipelineDesc& desc,
            uint64_t settle_every = GroupDrawer::kSettleTriangles, BaseTexture base = BaseTexture::Colour) {
    PipelineDesc d = desc;
    if (mirrored) d.mirrored = Switch::On;
    groups.draw(state, draw_calls, list, only, program, d, settle_every, base);
  }
  // The same for a depth pass's program, which reads only the alpha of a material's texture:
  // a cutout material's is drawn with its alpha alone (BaseTexture::Alpha).
  void draw_depth(const DrawList& list, std::optional<pack::AlphaMode> only, GLuint program, const PipelineDesc& desc,
                  uint64_t settle_every = GroupDrawer::kSettleTriangles) {
    draw(list, only, program, desc, settle_every, BaseTexture::Alpha);
  }
  // The same frame's context for another target: its colour and depth stand for the camera's
  // (a view drawn by the camera's passes, such as the mirror's), with its own lighting textures.
  PassContext for_view(const gl::Target& target, std::span<const gl::TextureBinding> textures, bool mirror) const {
    PassContext c = *this;
    c.camera = target;
    c.lighting = textures;
    c.mirrored = mirror;
    return c;
  }
};

}  // namespace meadow::view
