#include "runtime/cascades.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace meadow::view {

std::array<float, kCascades> cascade_splits(float n, float f, float lambda) {
  std::array<float, kCascades> s{};
  for (int i = 1; i <= kCascades; ++i) {
    const float t = float(i) / float(kCascades);
    const float log_split = n * std::pow(f / n, t);
    const float uniform = n + (f - n) * t;
    s[size_t(i - 1)] = lambda * log_split + (1.0f - lambda) * uniform;
  }
  s[kCascades - 1] = f;
  return s;
}

bool cascade_covers(const Cascade& kept, const Cascade& fresh) {
  return glm::dot(kept.light_direction, fresh.light_direction) > 0.99999f &&
         glm::length(fresh.centre - kept.centre) + fresh.slice_radius <= kept.radius;
}

CascadeSet fit_cascades(const CascadeInput& in) {
  CascadeSet out;
  const glm::vec3 fwd = glm::normalize(in.forward);
  const glm::vec3 right = glm::normalize(glm::cross(fwd, in.up));
  const glm::vec3 up = glm::cross(right, fwd);
  const float ty = std::tan(in.fov_y_radians * 0.5f), tx = ty * in.aspect;
  const glm::vec3 L = glm::normalize(in.light_direction);
  // The light's orientation depends on its direction alone, so a moving camera only translates
  // the cascades in light space, which the snapping below turns into whole texels.
  const glm::vec3 light_up = std::abs(L.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const glm::mat4 light_view = glm::lookAt(glm::vec3(0.0f), L, light_up);
  // Towards the light: every corner of the scene's bounds, so casters outside a slice still cast.
  float zmax = -1e30f;
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 p((c & 1) ? in.scene_max.x : in.scene_min.x, (c & 2) ? in.scene_max.y : in.scene_min.y,
                      (c & 4) ? in.scene_max.z : in.scene_min.z);
    const float z = (light_view * glm::vec4(p, 1.0f)).z;
    zmax = std::max(zmax, z);
  }
  const auto splits = cascade_splits(in.near_plane, in.shadow_distance, in.lambda);
  float slice_near = in.near_plane;
  for (int i = 0; i < kCascades; ++i) {
    const float slice_far = splits[size_t(i)];
    // The slice's bounding sphere, from its eight corners relative to the eye. Its radius
    // depends only on the projection; rounding it up keeps float noise from changing it.
    glm::vec3 corners[8];
    glm::vec3 centre(0.0f);
    for (int c = 0; c < 8; ++c) {
      const float d = (c & 4) ? slice_far : slice_near;
      corners[c] = fwd * d + right * (((c & 1) ? 1.0f : -1.0f) * tx * d) + up * (((c & 2) ? 1.0f : -1.0f) * ty * d);
      centre += corners[c] / 8.0f;
    }
    float radius = 0;
    for (const glm::vec3& c : corners) radius = std::max(radius, glm::length(c - centre));
    const float slice_radius = radius;
    radius = std::ceil(radius * in.margin * 16.0f) / 16.0f;
    const glm::vec3 world_centre = in.eye + centre;

    // Light space: x, y across the light; the centre snapped to whole texels.
    const float texel = 2.0f * radius / float(in.map_size);
    glm::vec3 lc = glm::vec3(light_view * glm::vec4(world_centre, 1.0f));
    lc.x = std::floor(lc.x / texel) * texel;
    lc.y = std::floor(lc.y / texel) * texel;
    // Depth: from the caster nearest the light (or the sphere, if nearer; but no farther out
    // than caster_reach, so that a world kilometres wide keeps the maps' depths spread over what
    // can cast here) to the sphere's far side; nothing beyond it is seen in this slice.
    // glm::ortho takes distances along -z; its ZO form maps them to clip z 0..1, as the
    // renderer's clip control has it (standard depth: 0 at the light).
    const float near_d = std::max(std::min(-zmax, -lc.z - radius), -lc.z - radius - in.caster_reach) - 1.0f;
    const float far_d = -lc.z + radius + 1.0f;
    const glm::mat4 proj = glm::orthoRH_ZO(lc.x - radius, lc.x + radius, lc.y - radius, lc.y + radius, near_d, far_d);
    Cascade& k = out.cascades[size_t(i)];
    k.view_proj = proj * light_view;
    k.split_far = slice_far;
    k.texel_world = texel;
    k.radius = radius;
    k.slice_radius = slice_radius;
    k.centre = world_centre;
    k.light_direction = L;
    slice_near = slice_far;
  }
  return out;
}

}  // namespace meadow::view
