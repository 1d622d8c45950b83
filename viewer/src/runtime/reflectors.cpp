#include "runtime/reflectors.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>

#include "runtime/runtime.h"

namespace meadow::view {

bool is_mirror_material(const pack::Material& m) {
  return m.shininess >= kMirrorShininess && m.alpha_mode == uint8_t(pack::AlphaMode::Opaque);
}

std::vector<Reflector> find_reflectors(std::span<const pack::Mesh> meshes, std::span<const pack::Batch> batches,
                                       std::span<const pack::Material> materials, const std::vector<bool>& instanced) {
  std::vector<Reflector> found;
  for (size_t m = 0; m < meshes.size(); ++m) {
    if (m < instanced.size() && instanced[m]) continue;
    const pack::Mesh& mesh = meshes[m];
    for (uint32_t b = mesh.first_batch; b < mesh.first_batch + mesh.batch_count && b < batches.size(); ++b) {
      const pack::Batch& batch = batches[b];
      if (batch.lod != 0 || batch.material >= materials.size() || !is_mirror_material(materials[batch.material])) continue;
      const glm::vec3 lo = glm::make_vec3(batch.bounds.min), hi = glm::make_vec3(batch.bounds.max);
      if (hi.y - lo.y > kMirrorFlatness || hi.x - lo.x < kMirrorMinSize || hi.z - lo.z < kMirrorMinSize) continue;
      const float height = 0.5f * (lo.y + hi.y);
      auto same = std::find_if(found.begin(), found.end(), [&](const Reflector& r) { return std::abs(r.height - height) <= 0.01f; });
      if (same == found.end()) {
        found.push_back({height, lo, hi});
      } else {
        same->lo = glm::min(same->lo, lo);
        same->hi = glm::max(same->hi, hi);
      }
    }
  }
  return found;
}

std::optional<Reflector> choose_reflector(std::span<const Reflector> mirrors, const Frustum& view, const glm::vec3& eye) {
  std::optional<Reflector> best;
  float best_distance = INFINITY;
  for (const Reflector& r : mirrors) {
    if (eye.y <= r.height + 0.1f || !view.intersects(r.lo, r.hi)) continue;
    const float d = glm::length(glm::clamp(eye, r.lo, r.hi) - eye);
    if (d < best_distance) {
      best_distance = d;
      best = r;
    }
  }
  return best;
}

glm::mat4 mirror_matrix(float height) {
  glm::mat4 m(1.0f);
  m[1][1] = -1.0f;
  m[3][1] = 2.0f * height;
  return m;
}

}  // namespace meadow::view
