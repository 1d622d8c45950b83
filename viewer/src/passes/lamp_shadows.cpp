#include "passes/lamp_shadows.h"

#include <glm/gtc/type_ptr.hpp>
#include <algorithm>
#include <limits>

#include "interface.h"
#include "runtime/thinning.h"
#include "shader_sources.h"

namespace meadow::view {

bool LampShadowsPass::init(int size, std::string& error) {
  size_ = size;
  opaque_ = gl::make_program(shaders::mesh_vert, shaders::lamp_depth_frag, "lamp_depth", error);
  if (!opaque_) return false;
  cutout_ = gl::make_program(
      {.vertex = shaders::mesh_vert, .fragment = shaders::lamp_depth_frag, .defines = "#define MEADOW_CUTOUT 1\n"},
      "lamp_depth_cutout", error);
  if (!cutout_) return false;
  // Off, the maps are one texel a face, so that the unit the shading declares holds a complete
  // texture of its kind; no lamp names a layer of it.
  const int side = std::max(size_, 1);
  maps_ = gl::make_texture(GL_TEXTURE_CUBE_MAP_ARRAY);
  glTextureStorage3D(maps_.id(), 1, GL_DEPTH_COMPONENT32F, side, side, 6 * kLampShadows);
  glTextureParameteri(maps_.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(maps_.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(maps_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(maps_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTextureParameteri(maps_.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTextureParameteri(maps_.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  // A soft edge that crosses from one face to the next filters across the seam.
  glTextureParameteri(maps_.id(), GL_TEXTURE_CUBE_MAP_SEAMLESS, GL_TRUE);
  if (size_ <= 0) return true;
  // A layer-face of a cube map array is layer 6 * cube + face.
  for (int i = 0; i < 6 * kLampShadows; ++i) {
    fbos_[size_t(i)] = gl::make_framebuffer();
    glNamedFramebufferTextureLayer(fbos_[size_t(i)].id(), GL_DEPTH_ATTACHMENT, maps_.id(), 0, i);
    glNamedFramebufferDrawBuffer(fbos_[size_t(i)].id(), GL_NONE);
  }
  return true;
}

void LampShadowsPass::invalidate(bool packs) {
  for (LampLayer& l : layers_) l.drawn = false;
  if (packs) trees_known_ = false;
}

bool LampShadowsPass::any_due() const {
  for (bool d : plan_.due)
    if (d) return true;
  return false;
}

namespace {
// Where mesh `m` of a rigs pack is: its modelled box's centre placed by `place`, with the box's
// reach around it (whatever way `place` turns it).
std::pair<glm::vec3, glm::vec3> rig_box(const GpuPack& p, size_t m, const glm::mat4& place) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (uint32_t b = p.meshes[m].first_batch; b < p.meshes[m].first_batch + p.meshes[m].batch_count; ++b) {
    lo = glm::min(lo, glm::make_vec3(p.batches[b].bounds.min));
    hi = glm::max(hi, glm::make_vec3(p.batches[b].bounds.max));
  }
  if (lo.x > hi.x) return {lo, hi};
  const glm::vec3 c = glm::vec3(place * glm::vec4(0.5f * (lo + hi), 1.0f));
  const glm::vec3 reach(0.5f * glm::length(hi - lo));
  return {c - reach, c + reach};
}

// Whether trees a lamp's map draws stand in its range.
bool trees_near(const std::map<std::string, GpuPack>& packs, const PointLight& l) {
  for (const auto& [key, p] : packs)
    if (p.kind == pack::PackKind::Trees && casting_trees_in_range(p.instances, p.instance_rank, l.position, l.range))
      return true;
  return false;
}

// Whether a rig near a lamp (now or last frame) moved.
bool rig_moved_near(const std::map<std::string, GpuPack>& packs, const PointLight& l, std::span<const glm::mat4> rigs,
                    std::span<const glm::mat4> last_rigs) {
  for (const auto& [key, p] : packs) {
    if (p.kind != pack::PackKind::Balloon) continue;
    for (size_t m = 0; m < p.meshes.size() && m < rigs.size(); ++m) {
      const glm::mat4 was = m < last_rigs.size() ? last_rigs[m] : glm::mat4(1.0f);
      if (rigs[m] == was) continue;
      const auto [lo, hi] = rig_box(p, m, rigs[m]);
      const auto [was_lo, was_hi] = rig_box(p, m, was);
      if (in_lamp_range(lo, hi, l.position, l.range) || in_lamp_range(was_lo, was_hi, l.position, l.range)) return true;
    }
  }
  return false;
}
}  // namespace

void LampShadowsPass::fit(const std::map<std::string, GpuPack>& packs, std::span<const PointLight> lamps,
                          std::span<const glm::mat4> views, const glm::vec3& eye, float fov_y_radians, float wind,
                          std::span<const glm::mat4> rigs, uint64_t frame) {
  plan_ = LampShadowPlan{};
  if (size_ <= 0) return;
  // Trees do not move about: which lamps have some in range is found again only when the packs
  // or the lamps change.
  if (!trees_known_ || trees_of_.size() != lamps.size() ||
      !std::equal(lamps.begin(), lamps.end(), trees_of_.begin(),
                  [](const PointLight& l, const LampInView& t) { return l.position == t.position && l.range == t.range; })) {
    trees_of_.clear();
    for (const PointLight& l : lamps) trees_of_.push_back({l.position, l.range, false, trees_near(packs, l)});
    trees_known_ = true;
  }
  std::vector<LampInView> seen = trees_of_;
  for (size_t i = 0; i < lamps.size(); ++i) {
    seen[i].sways = seen[i].sways && wind > 0;
    seen[i].moved = rig_moved_near(packs, lamps[i], rigs, last_rigs_);
  }
  last_rigs_.assign(rigs.begin(), rigs.end());
  std::vector<Frustum> frustums;
  for (const glm::mat4& v : views) frustums.push_back(Frustum::from(v));
  plan_ = plan_lamp_shadows(seen, frustums, eye, layers_, frame);
  for (int k = 0; k < kLampShadows; ++k) {
    if (!plan_.due[size_t(k)]) continue;
    views_[size_t(k)] = lamp_cube_views(layers_[size_t(k)].position, layers_[size_t(k)].range);
    for (int f = 0; f < 6; ++f) {
      DrawView v;
      v.view_proj = views_[size_t(k)][size_t(f)];
      v.thin_whole_trees = kThinShadowsWhole;
      v.order_from = layers_[size_t(k)].position;  // nearest the lamp first
      // The camera's LODs, so that a tree is shadowed by the form it is drawn in. A map drawn
      // with others stays while the camera moves; the trees in a lamp's range sway, so its map
      // is redrawn within a few frames (the static meshes have no LODs).
      v.eye = eye;
      v.fov_y_radians = fov_y_radians;
      v.wind = wind;
      v.rigs = rigs;
      lists_[size_t(6 * k + f)].gather(packs, v);
    }
  }
}

// Each due face: the distance to what the lamp sees, opaque casters then cutout ones. No
// polygon offset (the depth is written by the shader); the shading pushes its points off their
// surfaces instead (lamp_shadows.glsl).
void LampShadowsPass::run(PassContext& c, const ScenePrograms& programs, const std::function<void(int, int)>& bind_view) {
  const PipelineDesc opaque{.depth_order = DepthOrder::Standard};
  PipelineDesc cutout = opaque;
  cutout.cull = CullMode::None;
  const uint64_t whole = std::numeric_limits<uint64_t>::max();
  for (int k = 0; k < kLampShadows; ++k) {
    if (!plan_.due[size_t(k)]) continue;
    for (int f = 0; f < 6; ++f) {
      const size_t i = size_t(6 * k + f);
      c.begin({{fbos_[i].id(), size_, size_}, {.depth = true, .depth_value = far_depth(DepthOrder::Standard)}, {},
               {{MEADOW_TEX_BASE, programs.caster.id()}}});
      bind_view(k, f);
      c.draw(lists_[i], pack::AlphaMode::Opaque, opaque_.id(), opaque, whole);
      c.draw_depth(lists_[i], pack::AlphaMode::Cutout, cutout_.id(), cutout, whole);
    }
    c.groups.settle();
  }
}

}  // namespace meadow::view
