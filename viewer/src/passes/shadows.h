// The sun's shadow cascades: a depth texture array of one layer per cascade (runtime/cascades.h
// fits and schedules them), each drawn from the light with the casters whose shadows can fall
// where the camera looks. Compared when sampled by the shading (shadows.glsl), read as plain
// values by the shadow view (M).
#pragma once

#include <array>
#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <span>
#include <string>

#include "passes/pass.h"
#include "passes/scene_programs.h"
#include "runtime/cascades.h"

namespace meadow::view {

class ShadowsPass {
 public:
  // Metres from the camera beyond which instances (trees) cast no shadow.
  static constexpr float kInstanceDistance = 100.0f;

  // Texels per side of each cascade's map; 0: no shadows.
  void init(int size);
  int size() const { return size_; }
  GLuint maps() const { return maps_.id(); }
  // What casts shadows changed (a pack came or went, a finer mip arrived): redraw every cascade.
  void invalidate() { valid_ = false; }
  // Plans the frame's cascades for `f` (its scene bounds are taken from `packs`) and gathers the
  // lists of those it draws, with the camera's LODs (from `camera`, `fov_y_radians`) and the
  // frame's `wind` (DrawView::wind); false when there is nothing to cast or receive.
  bool fit(const std::map<std::string, GpuPack>& packs, ShadowFrame f, uint64_t frame, const glm::vec3& camera,
           float fov_y_radians, float wind, std::span<const glm::mat4> rigs);
  bool due(int k) const { return due_[size_t(k)]; }
  const CascadeSet& cascades() const { return cascades_; }
  // Draws the cascades due this frame; `bind_view(k)` binds cascade k's matrix.
  void run(PassContext& c, const ScenePrograms& programs, const std::function<void(int)>& bind_view);

 private:
  int size_ = 0;
  gl::Texture maps_;
  std::array<gl::Framebuffer, kCascades> fbos_;
  std::array<DrawList, kCascades> lists_;
  CascadeSet cascades_;                  // as each cascade was last drawn
  std::array<bool, kCascades> due_{};    // drawn this frame
  bool valid_ = false;                   // every cascade holds a drawing of the current scene
};

}  // namespace meadow::view
