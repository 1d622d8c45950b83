#include "passes/sky_occluder.h"

#include "interface.h"

#include <glm/gtc/matrix_transform.hpp>

namespace meadow::view {

bool SkyOccluderPass::init(std::string&) {
  map_ = gl::make_compared_depth_texture(kSize, 0);
  fbo_ = gl::make_framebuffer();
  glNamedFramebufferTexture(fbo_.id(), GL_DEPTH_ATTACHMENT, map_.id(), 0);
  glNamedFramebufferDrawBuffer(fbo_.id(), GL_NONE);
  return true;
}

bool SkyOccluderPass::fit(const std::map<std::string, GpuPack>& packs, const glm::vec3& camera, float rain_radius,
                          float fov_y_radians) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& [key, p] : packs)
    if (p.kind == pack::PackKind::Static || p.kind == pack::PackKind::Model) {
      lo = glm::min(lo, p.bounds_lo);
      hi = glm::max(hi, p.bounds_hi);
    }
  if (lo.x > hi.x) return false;
  // A square of the rain's diameter over the camera, moved in whole texels (so the roofs'
  // edges stay put as the camera moves), seen from above the highest roof.
  const float half = rain_radius * 1.05f;
  const float texel = 2.0f * half / float(kSize);
  const glm::vec2 c = glm::floor(glm::vec2(camera.x, camera.z) / texel) * texel;
  // Static geometry does not move: the map is redrawn only when it moved or the packs changed.
  redraw_ = !valid_ || c != centre_ || half != half_;
  half_ = half;
  if (!redraw_) return true;
  centre_ = c;
  valid_ = true;
  top_ = hi.y + 1.0f;
  range_ = hi.y - lo.y + 2.0f;
  // From above, looking down: view x is world x, view y is world -z.
  const glm::mat4 view = glm::lookAt(glm::vec3(c.x, top_, c.y), glm::vec3(c.x, top_ - 1.0f, c.y), glm::vec3(0, 0, -1));
  view_proj_ = glm::orthoRH_ZO(-half, half, -half, half, 0.0f, range_) * view;
  DrawView v;
  v.view_proj = view_proj_;
  v.eye = camera;
  v.fov_y_radians = fov_y_radians;
  v.pack_kinds = (1u << unsigned(pack::PackKind::Static)) | (1u << unsigned(pack::PackKind::Model));
  list_.gather(packs, v);
  return true;
}

void SkyOccluderPass::run(PassContext& c, const ScenePrograms& programs) {
  c.begin({{fbo_.id(), kSize, kSize}, {.depth = true, .depth_value = far_depth(DepthOrder::Standard)}, {},
           {{MEADOW_TEX_BASE, programs.caster.id()}}});
  // Standard depth, 0 at the top: the rain reads it as a height (rain.vert).
  const PipelineDesc from_above{.depth_order = DepthOrder::Standard, .cull = CullMode::None, .depth_clamp = Switch::On};
  c.draw(list_, pack::AlphaMode::Opaque, programs.depth_opaque.id(), from_above);
  c.draw_depth(list_, pack::AlphaMode::Cutout, programs.depth_cutout.id(), from_above);
}

}  // namespace meadow::view
