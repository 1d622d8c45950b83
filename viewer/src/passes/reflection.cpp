#include "passes/reflection.h"

#include <algorithm>

#include "interface.h"
#include "runtime/runtime.h"

namespace meadow::view {

static_assert(kMirrorShininess == float(MEADOW_MIRROR_SHININESS), "runtime/reflectors.h and shaders/interface.h agree");

void ReflectionPass::resize(int frame_width, int frame_height) {
  width_ = std::max(1, frame_width / 2);
  height_ = std::max(1, frame_height / 2);
  color_ = gl::make_texture(GL_TEXTURE_2D);
  glTextureStorage2D(color_.id(), kLevels, GL_RGBA16F, width_, height_);
  glTextureParameteri(color_.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(color_.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(color_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(color_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  depth_ = gl::make_texture(GL_TEXTURE_2D);
  glTextureStorage2D(depth_.id(), 1, GL_DEPTH_COMPONENT32F, width_, height_);
  fbo_ = gl::make_framebuffer();
  glNamedFramebufferTexture(fbo_.id(), GL_COLOR_ATTACHMENT0, color_.id(), 0);
  glNamedFramebufferTexture(fbo_.id(), GL_DEPTH_ATTACHMENT, depth_.id(), 0);
}

void ReflectionPass::update(const std::map<std::string, GpuPack>& packs) {
  mirrors_.clear();
  for (const auto& [key, p] : packs) {
    if (p.kind != pack::PackKind::Static && p.kind != pack::PackKind::Model) continue;
    const std::vector<Reflector> found = find_reflectors(p.meshes, p.batches, p.materials, p.mesh_instanced);
    mirrors_.insert(mirrors_.end(), found.begin(), found.end());
  }
}

bool ReflectionPass::fit(const std::map<std::string, GpuPack>& packs, const DrawView& camera) {
  const std::optional<Reflector> seen = choose_reflector(mirrors_, Frustum::from(camera.view_proj), camera.eye);
  if (!seen) return false;
  mirror_ = *seen;
  const glm::mat4 mirror = mirror_matrix(mirror_.height);
  view_proj_ = crop(camera.view_proj) * camera.view_proj * mirror;
  eye_ = glm::vec3(mirror * glm::vec4(camera.eye, 1.0f));
  DrawView view = camera;
  view.view_proj = view_proj_;
  view.eye = eye_;
  list_.gather(packs, view);
  return true;
}

glm::mat4 ReflectionPass::crop(const glm::mat4& camera_view_proj) {
  // The water's corners on screen, in [-1, 1]; all of it when one lies behind the eye.
  glm::vec2 lo(1.0f), hi(-1.0f);
  bool behind = false;
  for (int i = 0; i < 4; ++i) {
    const glm::vec3 p(i & 1 ? mirror_.hi.x : mirror_.lo.x, mirror_.height, i & 2 ? mirror_.hi.z : mirror_.lo.z);
    const glm::vec4 c = camera_view_proj * glm::vec4(p, 1.0f);
    if (c.w <= 1e-3f) {
      behind = true;
      break;
    }
    lo = glm::min(lo, glm::vec2(c) / c.w);
    hi = glm::max(hi, glm::vec2(c) / c.w);
  }
  // A margin of the coarsest mip's texel (8 of the target's) around it: the waves bend lookups a
  // little past the water's own pixels, and rough water's blur reaches that far; past the drawn
  // rectangle the target holds nothing of this frame.
  const glm::vec2 margin = 2.0f * float(1 << (kLevels - 1)) / glm::vec2(width_, height_);
  lo = behind ? glm::vec2(-1.0f) : glm::clamp(lo - margin, glm::vec2(-1.0f), glm::vec2(1.0f));
  hi = behind ? glm::vec2(1.0f) : glm::clamp(hi + margin, glm::vec2(-1.0f), glm::vec2(1.0f));
  hi = glm::max(hi, lo + 1e-3f);
  // As many texels across the rectangle as the whole target has across the frame.
  const glm::vec2 size = 0.5f * (hi - lo);  // of the frame, 0..1
  viewport_ = glm::clamp(glm::ivec2(glm::ceil(size * glm::vec2(width_, height_))), glm::ivec2(1), glm::ivec2(width_, height_));
  const glm::vec2 used = glm::vec2(viewport_) / glm::vec2(width_, height_);
  // The frame's u in the rectangle, (u - u0) / size, to the texels it took: scale and offset.
  const glm::vec2 scale = used / size, u0 = 0.5f * lo + 0.5f;
  uv_transform_ = glm::vec4(scale, -u0 * scale);
  uv_max_ = used - 0.5f / glm::vec2(width_, height_);
  // Clip space cropped: the rectangle becomes all of [-1, 1].
  glm::mat4 c(1.0f);
  c[0][0] = 2.0f / (hi.x - lo.x);
  c[1][1] = 2.0f / (hi.y - lo.y);
  c[3][0] = -(hi.x + lo.x) / (hi.x - lo.x);
  c[3][1] = -(hi.y + lo.y) / (hi.y - lo.y);
  return c;
}

glm::vec4 ReflectionPass::clip_plane() const {
  // A little above the surface: the water itself, and the shore under it, are not mirrored.
  return {0.0f, 1.0f, 0.0f, -(mirror_.height + 0.01f)};
}

void ReflectionPass::finish() { glGenerateTextureMipmap(color_.id()); }

}  // namespace meadow::view
