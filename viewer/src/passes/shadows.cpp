#include "passes/shadows.h"

#include "interface.h"
#include "runtime/thinning.h"

#include <limits>

namespace meadow::view {

void ShadowsPass::init(int size) {
  size_ = size;
  if (size_ <= 0) return;
  maps_ = gl::make_compared_depth_texture(size_, kCascades);
  for (int c = 0; c < kCascades; ++c) {
    fbos_[size_t(c)] = gl::make_framebuffer();
    glNamedFramebufferTextureLayer(fbos_[size_t(c)].id(), GL_DEPTH_ATTACHMENT, maps_.id(), 0, c);
    glNamedFramebufferDrawBuffer(fbos_[size_t(c)].id(), GL_NONE);
  }
}

bool ShadowsPass::fit(const std::map<std::string, GpuPack>& packs, ShadowFrame f, uint64_t frame,
                      const glm::vec3& camera, float fov_y_radians, float wind, std::span<const glm::mat4> rigs) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& [key, p] : packs) {
    lo = glm::min(lo, p.bounds_lo);
    hi = glm::max(hi, p.bounds_hi);
  }
  if (lo.x > hi.x) return false;  // nothing to cast or receive
  f.scene_min = lo;
  f.scene_max = hi;
  f.map_size = size_;
  const ShadowPlan plan = plan_shadows(f, cascades_, valid_, frame);
  cascades_ = plan.cascades;
  due_ = plan.due;
  for (int k = 0; k < kCascades; ++k) {
    if (!due_[size_t(k)]) continue;
    DrawView v;
    v.view_proj = cascades_.cascades[size_t(k)].view_proj;
    v.eye = camera;  // the camera's LODs, so shadows match what is seen
    v.thin_whole_trees = kThinShadowsWhole;
    v.far_cascade = k >= kThinFarCascade;
    v.receivers_view_proj = plan.receivers[size_t(k)];
    v.caster_sweep = plan.caster_sweep;
    // Nearest the sun first: a leaf hidden behind one already drawn fails the depth test before
    // its alpha test (the caster's sweep runs along the light).
    if (plan.caster_sweep != glm::vec3(0.0f)) v.order_along = glm::normalize(plan.caster_sweep);
    v.instance_distance = kInstanceDistance;
    v.fov_y_radians = fov_y_radians;
    v.wind = wind;
    v.rigs = rigs;
    lists_[size_t(k)].gather(packs, v);
  }
  valid_ = true;
  return true;
}

// Each cascade's depth from the light: opaque casters, then cutout ones through the alpha test
// (leaves cast leaf-shaped shadows, cards from both sides), both through mesh.vert, so wind moves
// shadows with the trees. Each cascade's depth range reaches back to the scene's farthest caster
// towards the light (depth clamp is a guard, not a need). The receiver's offset along its normal
// (shadows.glsl) is what keeps surfaces from shadowing themselves; the casters' slope-scaled
// offset is only half a depth slope. At two slopes (as before) the roof's shadow under the
// eaves, a window box's on the wall and a path's edge came loose from what casts them: the
// Look views gained 0.000 to 0.011 SSIM(1/4) at half a slope (house_close 0.877 to 0.888)
// with no acne; below it the MAD rises. (The constant offset counts for little in a float
// depth map.)
void ShadowsPass::run(PassContext& c, const ScenePrograms& programs, const std::function<void(int)>& bind_view) {
  const PipelineDesc opaque{
      .depth_order = DepthOrder::Standard, .depth_clamp = Switch::On, .slope_bias = 0.5f, .constant_bias = 1.0f};
  PipelineDesc cutout = opaque;
  cutout.cull = CullMode::None;
  for (int k = 0; k < kCascades; ++k) {
    if (!due_[size_t(k)]) continue;
    c.begin({{fbos_[size_t(k)].id(), size_, size_}, {.depth = true, .depth_value = far_depth(DepthOrder::Standard)}, {},
             {{MEADOW_TEX_BASE, programs.caster.id()}}});
    bind_view(k);
    // A cascade's bins (depth only, small triangles) are small enough to settle as a whole,
    // which costs less frame time than settling them in parts.
    const uint64_t whole = std::numeric_limits<uint64_t>::max();
    c.draw(lists_[size_t(k)], pack::AlphaMode::Opaque, programs.depth_opaque.id(), opaque, whole);
    c.draw_depth(lists_[size_t(k)], pack::AlphaMode::Cutout, programs.depth_cutout.id(), cutout, whole);
    c.groups.settle();
  }
}

}  // namespace meadow::view
