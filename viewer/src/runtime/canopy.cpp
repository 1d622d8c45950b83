#include "runtime/canopy.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace meadow::view {

std::optional<Canopy> canopy_of(pack::PackKind kind, const pack::Batch& batch, pack::AlphaMode material_alpha) {
  if (kind != pack::PackKind::Trees || material_alpha != pack::AlphaMode::Cutout) return std::nullopt;
  const glm::vec3 lo(batch.bounds.min[0], batch.bounds.min[1], batch.bounds.min[2]);
  const glm::vec3 hi(batch.bounds.max[0], batch.bounds.max[1], batch.bounds.max[2]);
  const glm::vec3 half = 0.5f * (hi - lo);
  const float radius = std::max(half.x, half.z);
  // Also false for NaN bounds.
  if (!(radius > 0.0f) || !(half.y > 0.0f)) return std::nullopt;
  return Canopy{0.5f * (lo + hi), 1.0f / radius, 1.0f / half.y};
}

namespace {

pack::AlphaMode alpha_of(const pack::Batch& b, std::span<const pack::Material> materials) {
  return b.material < materials.size() ? pack::AlphaMode(materials[b.material].alpha_mode) : pack::AlphaMode::Blend;
}

// A mesh's batches, [first, end), within the table.
std::pair<size_t, size_t> batch_range(const pack::Mesh& mesh, size_t batch_count) {
  const size_t first = std::min<size_t>(mesh.first_batch, batch_count);
  return {first, std::min<size_t>(first + mesh.batch_count, batch_count)};
}

// A mesh's crown box in model space: the union of its finest level's crown batches (canopy_of).
struct Box {
  glm::vec3 lo{1e30f}, hi{-1e30f};
  bool valid() const { return lo.x <= hi.x; }
};

Box finest_crown_box(pack::PackKind kind, const pack::Mesh& mesh, std::span<const pack::Batch> batches,
                     std::span<const pack::Material> materials) {
  const auto [first, end] = batch_range(mesh, batches.size());
  auto crown = [&](size_t b) { return canopy_of(kind, batches[b], alpha_of(batches[b], materials)).has_value(); };
  uint32_t finest = UINT32_MAX;
  for (size_t b = first; b < end; ++b)
    if (crown(b)) finest = std::min(finest, batches[b].lod);
  Box box;
  for (size_t b = first; b < end; ++b)
    if (batches[b].lod == finest && crown(b)) {
      box.lo = glm::min(box.lo, glm::vec3(batches[b].bounds.min[0], batches[b].bounds.min[1], batches[b].bounds.min[2]));
      box.hi = glm::max(box.hi, glm::vec3(batches[b].bounds.max[0], batches[b].bounds.max[1], batches[b].bounds.max[2]));
    }
  return box;
}

}  // namespace

std::vector<BatchCrown> batch_crowns(pack::PackKind kind, std::span<const pack::Mesh> meshes,
                                     std::span<const pack::Batch> batches, std::span<const pack::Material> materials) {
  std::vector<BatchCrown> out(batches.size());
  for (size_t b = 0; b < batches.size(); ++b)
    if (const auto crown = canopy_of(kind, batches[b], alpha_of(batches[b], materials))) out[b] = {CrownPart::Leaves, *crown};
  for (const pack::Mesh& mesh : meshes) {
    const Box crown = finest_crown_box(kind, mesh, batches, materials);
    if (!crown.valid()) continue;  // no crown: a post, not a tree
    const glm::vec3 half = 0.5f * (crown.hi - crown.lo);
    const Canopy box{0.5f * (crown.lo + crown.hi), 1.0f / std::max(half.x, half.z), 1.0f / half.y};
    const auto [first, end] = batch_range(mesh, batches.size());
    for (size_t t = first; t < end; ++t)
      if (alpha_of(batches[t], materials) == pack::AlphaMode::Opaque && out[t].part == CrownPart::None)
        out[t] = {CrownPart::Trunk, box};
  }
  return out;
}

}  // namespace meadow::view

namespace meadow::view {

std::vector<Crown> crowns_of(pack::PackKind kind, std::span<const pack::Instance> instances,
                             std::span<const pack::Mesh> meshes, std::span<const pack::Batch> batches,
                             std::span<const pack::Material> materials) {
  std::vector<Box> boxes(meshes.size());
  for (size_t m = 0; m < meshes.size(); ++m) boxes[m] = finest_crown_box(kind, meshes[m], batches, materials);
  std::vector<Crown> out;
  for (const pack::Instance& in : instances) {
    if (in.mesh >= boxes.size() || !boxes[in.mesh].valid()) continue;
    const Box& box = boxes[in.mesh];
    const float* t = in.transform;
    auto place = [&](glm::vec3 p) {
      return glm::vec3(t[0] * p.x + t[1] * p.y + t[2] * p.z + t[3], t[4] * p.x + t[5] * p.y + t[6] * p.z + t[7],
                       t[8] * p.x + t[9] * p.y + t[10] * p.z + t[11]);
    };
    // Trees stand upright with near-uniform scale: the first column's length is the scale.
    const float scale = std::sqrt(t[0] * t[0] + t[4] * t[4] + t[8] * t[8]);
    const glm::vec3 half = 0.5f * (box.hi - box.lo) * scale;
    const glm::vec3 c = place(0.5f * (box.lo + box.hi));
    Crown crown;
    crown.xz = glm::vec2(c.x, c.z);
    crown.radius = std::max(half.x, half.z);
    crown.center_y = c.y;
    crown.top_y = c.y + half.y;
    crown.foot_y = std::min(in.bounds.min[1], c.y - half.y);
    if (std::isfinite(crown.radius) && crown.radius > 0.0f && std::isfinite(c.x + c.y + c.z + crown.top_y + crown.foot_y))
      out.push_back(crown);
  }
  return out;
}

ForestShade forest_shade(std::span<const Crown> crowns, float cell, int max_side) {
  ForestShade s;
  if (crowns.empty() || !(cell > 0.0f) || max_side < 1) return s;
  // How far a crown's shade reaches: its blocking falls with the cube of the distance, to about
  // a tenth of what it is underneath at one and a half times its height past its rim. (Farther
  // out, what the forest hides is low sky, little of a level surface's light, and Blender's
  // render shows the meadows beside the stands unshaded.)
  auto height_of = [](const Crown& c) { return std::max(c.center_y - c.foot_y, 0.5f * c.radius); };
  auto reach_of = [&](const Crown& c) { return std::min(1.5f * height_of(c) + c.radius, 30.0f); };
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const Crown& c : crowns) {
    lo = glm::min(lo, c.xz - reach_of(c));
    hi = glm::max(hi, c.xz + reach_of(c));
  }
  const float side = std::max(hi.x - lo.x, hi.y - lo.y);
  s.cell = std::max(cell, side / float(max_side));
  s.origin = lo;
  s.width = std::max(1, int(std::ceil((hi.x - lo.x) / s.cell)));
  s.height = std::max(1, int(std::ceil((hi.y - lo.y) / s.cell)));
  const size_t n = size_t(s.width) * size_t(s.height);
  std::vector<float> depth(n, 0.0f), foot(n, 0.0f), top(n, -1e30f);
  for (const Crown& c : crowns) {
    const float h = height_of(c), reach = reach_of(c);
    const float r2 = c.radius * c.radius;
    const int x0 = std::max(0, int((c.xz.x - reach - lo.x) / s.cell)), x1 = std::min(s.width - 1, int((c.xz.x + reach - lo.x) / s.cell));
    const int z0 = std::max(0, int((c.xz.y - reach - lo.y) / s.cell)), z1 = std::min(s.height - 1, int((c.xz.y + reach - lo.y) / s.cell));
    for (int z = z0; z <= z1; ++z)
      for (int x = x0; x <= x1; ++x) {
        const glm::vec2 d = lo + (glm::vec2(x, z) + 0.5f) * s.cell - c.xz;
        const float d2 = glm::dot(d, d);
        if (d2 > reach * reach) continue;
        const float dd2 = d2 + h * h;
        // r^2 / D^2 is the covered share of the sky (sin^2 of the ball's angular radius, whole
        // when the point is inside it), times sin(e) = h / D for the angle it is seen at.
        const float f = kCrownDensity * std::min(r2 / dd2, 1.0f) * h / std::sqrt(dd2);
        const size_t i = size_t(z) * size_t(s.width) + size_t(x);
        depth[i] += f;
        foot[i] += f * c.foot_y;
        top[i] = std::max(top[i], c.top_y);
      }
  }
  s.texels.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (!(depth[i] > 0.0f)) {
      s.texels[i] = glm::vec3(1.0f, 0.0f, 0.0f);  // open: nothing overhead
      continue;
    }
    s.texels[i] = glm::vec3(std::exp(-depth[i]), foot[i] / depth[i], top[i]);
  }
  return s;
}

}  // namespace meadow::view
