// The sky occluder: the depth of the static geometry seen from straight above, in a square of
// the rain's diameter around the camera: the first surface below the sky (roofs, the ground,
// anything static). Rain stops there (none falls inside the barn), wet surfaces are those it
// reaches, and what lies under a roof gets little of the sky's light. Redrawn only when it
// moved a texel or the static geometry changed.
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <string>

#include "passes/pass.h"
#include "passes/scene_programs.h"

namespace meadow::view {

class SkyOccluderPass {
 public:
  static constexpr int kSize = 512;  // texels per side

  bool init(std::string& error);
  // The static geometry changed (a pack came or went, a finer mip arrived): redraw it.
  void invalidate() { valid_ = false; }
  // Places the square over the camera and, when it must be redrawn, gathers its list; false
  // when the scene has no static geometry.
  bool fit(const std::map<std::string, GpuPack>& packs, const glm::vec3& camera, float rain_radius, float fov_y_radians);
  bool redraw() const { return redraw_; }  // this frame
  // Draws it; the view slot of its matrix must be bound.
  void run(PassContext& c, const ScenePrograms& programs);

  GLuint texture() const { return map_.id(); }
  const glm::mat4& view_proj() const { return view_proj_; }  // world to the map (standard depth, 0 at the top)
  float top() const { return top_; }      // world height of depth 0
  float range() const { return range_; }  // metres from depth 0 to depth 1
  float half() const { return half_; }    // half the square's side, metres

 private:
  gl::Texture map_;
  gl::Framebuffer fbo_;
  DrawList list_;
  glm::mat4 view_proj_{1.0f};
  float top_ = 0, range_ = 1, half_ = 1;
  glm::vec2 centre_{0.0f};
  bool redraw_ = false;  // this frame: it moved, or the static geometry changed
  bool valid_ = false;   // holds the static geometry as it is
};

}  // namespace meadow::view
