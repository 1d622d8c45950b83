// The lamps' shadows: a cube map array of depths, a cube per lamp that casts shadows (up to
// kLampShadows of those whose range meets the view; runtime/lamp_shadows.h plans which and
// when), each face drawn from the lamp with the casters in its range: opaque ones, then cutout
// ones through the alpha test, both through mesh.vert, so the trees' sway moves their shadows
// when a map is redrawn. Each face holds the distance from the lamp over its range
// (shaders/lamp_depth.frag); the shading compares against it (shaders/lamp_shadows.glsl).
#pragma once

#include <array>
#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "passes/pass.h"
#include "passes/scene_programs.h"
#include "runtime/frame_state.h"
#include "runtime/lamp_shadows.h"

namespace meadow::view {

class LampShadowsPass {
 public:
  // `size`: texels per side of a cube's face; 0: lamps cast no shadows (the maps are then a
  // single texel that nothing samples).
  bool init(int size, std::string& error);
  int size() const { return size_; }
  GLuint maps() const { return maps_.id(); }
  // What casts shadows changed: redraw every map. `packs`: a pack came or went (which lamps have
  // trees in range is found again); else a finer mip arrived (cutout casters test its alpha).
  void invalidate(bool packs);
  // Plans the frame for `lamps` (the frame's point lights) seen through `views` (the camera's
  // frustum, and the mirror's while it is drawn) from `eye`, and gathers the lists of the faces
  // due, with the LODs the camera sees; each rig's mesh is where `rigs` puts it, and the trees
  // sway when `wind` > 0.
  void fit(const std::map<std::string, GpuPack>& packs, std::span<const PointLight> lamps,
           std::span<const glm::mat4> views, const glm::vec3& eye, float fov_y_radians, float wind,
           std::span<const glm::mat4> rigs, uint64_t frame);
  // Each lamp's layer this frame; -1: it casts none.
  int layer_of(size_t lamp) const { return lamp < plan_.layer.size() ? plan_.layer[lamp] : -1; }
  bool any_due() const;
  bool due(int layer) const { return plan_.due[size_t(layer)]; }
  const glm::mat4& face_view(int layer, int face) const { return views_[size_t(layer)][size_t(face)]; }
  const glm::vec3& lamp_position(int layer) const { return layers_[size_t(layer)].position; }
  float lamp_range(int layer) const { return layers_[size_t(layer)].range; }
  // Draws the faces due this frame; `bind_view(layer, face)` binds that face's view.
  void run(PassContext& c, const ScenePrograms& programs, const std::function<void(int, int)>& bind_view);

 private:
  int size_ = 0;
  gl::Program opaque_, cutout_;  // mesh.vert with lamp_depth.frag
  gl::Texture maps_;
  std::array<gl::Framebuffer, 6 * kLampShadows> fbos_;
  std::array<DrawList, 6 * kLampShadows> lists_;
  std::array<LampLayer, kLampShadows> layers_{};
  std::array<std::array<glm::mat4, 6>, kLampShadows> views_{};
  LampShadowPlan plan_;
  std::vector<glm::mat4> last_rigs_;  // last frame's places of the rigs' meshes
  // Each lamp as last planned, `sways` saying whether trees stand in its range (wind aside).
  std::vector<LampInView> trees_of_;
  bool trees_known_ = false;
};

}  // namespace meadow::view
