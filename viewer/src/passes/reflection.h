// The lake's mirror: the world above a level, glossy surface (runtime/reflectors.h) seen from
// the camera mirrored in that surface's plane, at half the frame's size, clipped at the
// surface, in linear light (before the tone curve) with a few mips. The camera's own passes
// draw it (prepass, opaque, cutout, sky), into this target and winding the other way round;
// then mesh.frag reads it where it shades that surface (water.glsl): the waves bend the lookup,
// the water's roughness picks the mip, Fresnel's term weighs it. It runs only when a mirror is
// in view and the camera is above it, and draws only the part of the frame the mirror's box
// covers: the view is cropped to that rectangle (its frustum narrowed, so it gathers less too),
// drawn at the same density into the corner of the target.
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "draw_list.h"
#include "gl.h"
#include "passes/pass.h"
#include "runtime/reflectors.h"

namespace meadow::view {

class ReflectionPass {
 public:
  static constexpr int kLevels = 4;  // mips: the roughest water's blur, at half size

  // The frame's size changed: the target follows it, at half of it.
  void resize(int frame_width, int frame_height);
  // The packs changed: finds their mirrors again.
  void update(const std::map<std::string, GpuPack>& packs);
  // Chooses the mirror `camera` sees and, when there is one, gathers the mirrored view's draw
  // list and works out its matrices; false when none is in view.
  bool fit(const std::map<std::string, GpuPack>& packs, const DrawView& camera);

  // This frame's mirror (valid after fit() returned true).
  float height() const { return mirror_.height; }
  const glm::mat4& view_proj() const { return view_proj_; }  // the camera's, mirrored
  glm::vec3 eye() const { return eye_; }                      // the camera mirrored
  glm::vec4 clip_plane() const;                               // what it keeps: above the water
  const DrawList& list() const { return list_; }

  // The part of the target this frame draws (its corner at the origin).
  gl::Target target() const { return {fbo_.id(), viewport_.x, viewport_.y}; }
  // The frame's [0, 1] coordinates to the texture's: xy scale, zw offset; and the most of the
  // texture's coordinates the drawn part reaches.
  glm::vec4 uv_transform() const { return uv_transform_; }
  glm::vec2 uv_max() const { return uv_max_; }
  GLuint texture() const { return color_.id(); }
  // After the passes drew it: its mips, for rough water.
  void finish();

  size_t mirror_count() const { return mirrors_.size(); }

 private:
  std::vector<Reflector> mirrors_;
  Reflector mirror_;
  glm::mat4 view_proj_{1.0f};
  glm::vec3 eye_{0.0f};
  glm::ivec2 viewport_{1, 1};
  glm::vec4 uv_transform_{1.0f, 1.0f, 0.0f, 0.0f};
  glm::vec2 uv_max_{1.0f};
  // Crops the view to the mirror's rectangle on screen: the crop of clip space and the
  // viewport, texture transform and bound that go with it.
  glm::mat4 crop(const glm::mat4& camera_view_proj);
  DrawList list_;
  int width_ = 0, height_ = 0;
  gl::Texture color_, depth_;
  gl::Framebuffer fbo_;
};

}  // namespace meadow::view
