#include "runtime/cascades.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "runtime/runtime.h"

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

// The sphere bounds what the kept map's depth range and receivers (plan_shadows) allow for: a
// turn of some 9 degrees, a move along the light; the rectangle what its texels span.
bool cascade_covers(const Cascade& kept, const Cascade& fresh) {
  return glm::dot(kept.light_direction, fresh.light_direction) > 0.99999f &&
         glm::length(fresh.centre - kept.centre) + fresh.slice_radius <= kept.radius &&
         glm::all(glm::greaterThanEqual(fresh.slice_lo, kept.map_lo)) && glm::all(glm::lessThanEqual(fresh.slice_hi, kept.map_hi));
}

int auto_shadow_size(bool software, int frame_width, int frame_height) {
  if (!software) return 2048;
  int size = 256;
  while (size < std::max(frame_width, frame_height) && size < 1024) size *= 2;
  return size;
}

namespace {

struct MapRectangle {
  glm::vec2 slice_lo, slice_hi;  // the slice's own bounds across the light
  glm::vec2 corner, extent;      // what the map spans
};

// Across the light (x, y): the slice's rectangle, widened by the margin and a texel a side (the
// snapping moves it by up to one) and rounded up to steps of a sixteenth of the sphere's
// diameter, no wider than the sphere's square (as the camera turns, the rectangle changes now
// and then, by a step; a move alone does not change it), its corner snapped to whole texels.
// Against the sphere's square, the texels are 1.07x to 1.78x finer along one side and 1.14x to
// 2.67x along the other from the Look views' day cameras, and the casters outside the rectangle
// are left out.
MapRectangle map_rectangle(const glm::vec3 (&corners)[8], const CascadeInput& in, const glm::mat4& light_view, float radius) {
  MapRectangle r{glm::vec2(1e30f), glm::vec2(-1e30f), {}, {}};
  for (const glm::vec3& c : corners) {
    const glm::vec2 q = glm::vec2(light_view * glm::vec4(in.eye + c, 1.0f));
    r.slice_lo = glm::min(r.slice_lo, q);
    r.slice_hi = glm::max(r.slice_hi, q);
  }
  const float step = 2.0f * radius / 16.0f, slack = 2.0f * (2.0f * radius / float(in.map_size));
  r.extent = glm::min(glm::ceil(((r.slice_hi - r.slice_lo) * in.margin + slack) / step) * step, glm::vec2(2.0f * radius + slack));
  const glm::vec2 texel = r.extent / float(in.map_size);
  r.corner = glm::floor((0.5f * (r.slice_lo + r.slice_hi - r.extent)) / texel) * texel;
  return r;
}

}  // namespace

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
    // depends only on the projection; rounding it up keeps float noise from changing it. The
    // slice as the shader samples this map: from the blend band at the previous one's end.
    glm::vec3 corners[8];
    glm::vec3 centre(0.0f);
    const float sampled_near = i == 0 ? slice_near : slice_near * (1.0f - kCascadeBand);
    for (int c = 0; c < 8; ++c) {
      const float d = (c & 4) ? slice_far : sampled_near;
      corners[c] = fwd * d + right * (((c & 1) ? 1.0f : -1.0f) * tx * d) + up * (((c & 2) ? 1.0f : -1.0f) * ty * d);
      centre += corners[c] / 8.0f;
    }
    float radius = 0;
    for (const glm::vec3& c : corners) radius = std::max(radius, glm::length(c - centre));
    const float slice_radius = radius;
    radius = std::ceil(radius * in.margin * 16.0f) / 16.0f;
    const glm::vec3 lc = glm::vec3(light_view * glm::vec4(in.eye + centre, 1.0f));

    const MapRectangle rect = map_rectangle(corners, in, light_view, radius);
    const glm::vec2 corner = rect.corner, extent = rect.extent, texel = extent / float(in.map_size);
    // Depth: from the caster nearest the light (or the sphere, if nearer; but no farther out
    // than caster_reach, so that a world kilometres wide keeps the maps' depths spread over what
    // can cast here) to the sphere's far side; nothing beyond it is seen in this slice.
    // glm::ortho takes distances along -z; its ZO form maps them to clip z 0..1, as the
    // renderer's clip control has it (standard depth: 0 at the light).
    const float near_d = std::max(std::min(-zmax, -lc.z - radius), -lc.z - radius - in.caster_reach) - 1.0f;
    const float far_d = -lc.z + radius + 1.0f;
    const glm::mat4 proj = glm::orthoRH_ZO(corner.x, corner.x + extent.x, corner.y, corner.y + extent.y, near_d, far_d);
    Cascade& k = out.cascades[size_t(i)];
    k.view_proj = proj * light_view;
    k.split_far = slice_far;
    k.texel_world = std::max(texel.x, texel.y);
    k.radius = radius;
    k.slice_radius = slice_radius;
    k.centre = in.eye + centre;
    k.map_lo = corner;
    k.map_hi = corner + extent;
    k.slice_lo = rect.slice_lo;
    k.slice_hi = rect.slice_hi;
    k.light_direction = L;
    slice_near = slice_far;
  }
  return out;
}

}  // namespace meadow::view

namespace meadow::view {

ShadowPlan plan_shadows(const ShadowFrame& f, const CascadeSet& kept, bool kept_valid, uint64_t frame) {
  CascadeInput c;
  c.eye = f.eye;
  c.forward = f.forward;
  c.fov_y_radians = f.fov_y_radians;
  c.aspect = f.aspect;
  c.near_plane = f.near_plane;
  c.light_direction = f.light_direction;
  c.map_size = f.map_size;
  c.scene_min = f.scene_min;
  c.scene_max = f.scene_max;
  // Shadows over the distance the view looks at in this scene, within its bounds.
  c.shadow_distance = std::clamp(glm::length(f.scene_max - f.scene_min) * 0.5f, 4.0f * c.near_plane + 1.0f, 150.0f);
  // A cascade not drawn this frame keeps the matrix it was drawn with, so what it holds is
  // sampled where it was drawn; its rectangle has a margin for the frame the camera moves
  // meanwhile, and it is drawn anyway when the view left it or the light turned (a jump, a
  // flick, 5 or 6, the moon taking over).
  c.margin = 1.08f;
  // How far a shadow reaches along the light: the tallest caster's, the lower the light the
  // longer. Casters farther towards the light than that cannot shade the view; the cascades'
  // depth ranges stop there (depth clamp keeps anything nearer at the near plane).
  const glm::vec3 light = glm::normalize(f.light_direction);
  const float shadow_reach = kTallestCaster / std::max(-light.y, 0.15f);
  c.caster_reach = shadow_reach;
  const CascadeSet fresh = fit_cascades(c);
  ShadowPlan plan;
  plan.cascades = kept;
  plan.caster_sweep = light * shadow_reach;
  // Where each cascade's shadows are received: the slice of the camera's view that samples it
  // (from the blend band at the previous cascade's end to its own end), widened in angle (tan of
  // the half angles 1/0.7) and in depth (a quarter nearer, a tenth farther, and a metre), since
  // the outer cascades are redrawn every third frame and the camera may have moved or turned
  // meanwhile (as far as cascade_covers lets a kept cascade serve: about 9 degrees; a turn
  // brings the slice's near corners nearer along the new view). A caster whose shadow falls
  // only on nearer or farther slices is left out of this cascade: a near tree's shadow is drawn
  // in the near cascade alone, not again in the coarse ones.
  for (int k = 0; k < kCascades; ++k) {
    const size_t i = size_t(k);
    const float begin = k == 0 ? c.near_plane : fresh.cascades[i - 1].split_far * (1.0f - kCascadeBand);
    const float end = fresh.cascades[i].split_far;
    glm::mat4 slice = camera_projection(c.fov_y_radians, c.aspect, std::max(c.near_plane, begin * 0.75f - 1.0f), end * 1.1f + 1.0f);
    slice[0][0] *= 0.7f;
    slice[1][1] *= 0.7f;
    plan.receivers[i] = slice * f.view;
    plan.due[i] = !kept_valid || k == 0 || int(frame % (kCascades - 1)) == k - 1 ||
                  !cascade_covers(kept.cascades[i], fresh.cascades[i]);
    if (plan.due[i]) plan.cascades.cascades[i] = fresh.cascades[i];
  }
  return plan;
}

}  // namespace meadow::view
