#include "draw_list.h"

#include <algorithm>
#include <cstring>
#include <glm/gtc/type_ptr.hpp>
#include <tuple>

#include "runtime/thinning.h"

namespace meadow::view {

namespace {

void row_major_3x4(const glm::mat4& m, float out[12]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out[r * 4 + c] = m[c][r];
}

struct Item {
  uint32_t pack;  // its place among the packs, by key: orders groups deterministically
  const GpuPack* gpu;
  uint32_t geometry;  // Indices chunk
  uint32_t material;
  uint32_t batch;
  pack::AlphaMode mode;  // the material's
  float distance;        // its place near to far in the view's order (ViewTests::order)
  float group_near = 0;  // the nearest distance of its group (pack, geometry, material)
  float batch_near = 0;  // the nearest distance of its batch within the group
  InstanceRecord record;
  auto group() const { return std::tuple{pack, geometry, material}; }
};

// What a view keeps of a box, and where the box stands in the list's order.
struct ViewTests {
  const DrawView& view;
  Frustum frustum, receivers;
  bool sweep, along;
  explicit ViewTests(const DrawView& v)
      : view(v), frustum(Frustum::from(v.view_proj)), receivers(Frustum::from(v.receivers_view_proj)),
        sweep(v.caster_sweep != glm::vec3(0.0f)), along(v.order_along != glm::vec3(0.0f)) {}
  // In this view, and (for a shadow view) casting where the receivers are.
  bool visible(const glm::vec3& lo, const glm::vec3& hi) const {
    if (!frustum.intersects(lo, hi)) return false;
    return !sweep || receivers.intersects(glm::min(lo, lo + view.caster_sweep), glm::max(hi, hi + view.caster_sweep));
  }
  float from_eye(const glm::vec3& lo, const glm::vec3& hi) const { return distance_to_box(view.eye, lo, hi); }
  // Near to far from the eye, unless the view orders from its light (DrawView::order_along,
  // order_from).
  float order(const glm::vec3& lo, const glm::vec3& hi) const {
    if (along) return first_along(view.order_along, lo, hi);
    return distance_to_box(view.order_from.value_or(view.eye), lo, hi);
  }
};

// Every batch the view sees, placed: the meshes no instance places (where they are, or where
// their rig is), at LOD 0, and the instances, culled one by one with LOD by distance from the
// eye (and by how steeply the eye looks down on a far form: lod_seen_from).
std::vector<Item> collect(const std::map<std::string, GpuPack>& packs, const DrawView& view, DrawCounts& counts) {
  const ViewTests seen(view);
  const float identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  float place[12];
  std::vector<Item> items;
  uint32_t pack_index = 0;
  for (const auto& [key, p] : packs) {
    const uint32_t index = pack_index++;
    if (!view.takes(p.kind)) continue;
    const bool balloon = p.kind == pack::PackKind::Balloon;
    for (size_t m = 0; m < p.meshes.size(); ++m) {
      if (p.mesh_instanced[m]) continue;
      // A rig's mesh moves with its path; every other mesh stays where it was modelled.
      const bool moves = balloon && m < view.rigs.size();
      if (moves) row_major_3x4(view.rigs[m], place);
      for (uint32_t b = p.meshes[m].first_batch; b < p.meshes[m].first_batch + p.meshes[m].batch_count; ++b) {
        const pack::Batch& batch = p.batches[b];
        if (batch.lod != 0) continue;
        glm::vec3 lo = glm::make_vec3(batch.bounds.min), hi = glm::make_vec3(batch.bounds.max);
        if (moves) {
          const glm::vec3 c = glm::vec3(view.rigs[m] * glm::vec4(0.5f * (lo + hi), 1.0f));
          const glm::vec3 e = glm::vec3(glm::length(hi - lo) * 0.5f);
          lo = c - e;
          hi = c + e;
        }
        if (!seen.visible(lo, hi)) {
          ++counts.culled;
          continue;
        }
        Item it{index, &p, batch.index_chunk, batch.material, b, pack::AlphaMode(p.materials[batch.material].alpha_mode),
                seen.order(lo, hi), 0, 0, {}};
        std::memcpy(it.record.xform, moves ? place : identity, sizeof identity);
        it.record.batch = b;
        items.push_back(it);
      }
    }
    const bool sways = !p.instance_sway.empty() && view.wind > 0.0f;
    for (const pack::Instance& inst : p.instances) {
      const size_t i = size_t(&inst - p.instances.data());
      const glm::vec3 lo = glm::make_vec3(inst.bounds.min), hi = glm::make_vec3(inst.bounds.max);
      const float reach = sways ? p.instance_sway[i] * view.wind : 0.0f;
      const glm::vec3 widen(reach, 0.0f, reach);
      if (!seen.visible(lo - widen, hi + widen) || seen.from_eye(lo, hi) > view.instance_distance) {
        ++counts.culled;
        continue;
      }
      const pack::Mesh& mesh = p.meshes[inst.mesh];
      const glm::vec3 c = 0.5f * (lo + hi);
      const uint32_t lod = lod_seen_from(view.eye, c, 0.5f * glm::length(hi - lo), mesh.lod_count, view.fov_y_radians);
      if (!p.instance_rank.empty() &&
          p.instance_rank[i] > drawn_rank(lod, view.thin_whole_trees, view.far_cascade)) {
        ++counts.thinned;
        continue;
      }
      ++counts.instances;
      ++counts.instance_lods[std::min<uint32_t>(lod, 3)];
      for (uint32_t b = mesh.first_batch; b < mesh.first_batch + mesh.batch_count; ++b) {
        const pack::Batch& batch = p.batches[b];
        if (batch.lod != lod) continue;
        Item it{index, &p, batch.index_chunk, batch.material, b, pack::AlphaMode(p.materials[batch.material].alpha_mode),
                seen.order(lo, hi), 0, 0, {}};
        std::memcpy(it.record.xform, inst.transform, sizeof inst.transform);
        it.record.batch = b;
        it.record.wind_phase = inst.params[0];
        it.record.wind_strength = p.kind == pack::PackKind::Trees ? inst.params[1] : 0.0f;
        items.push_back(it);
      }
    }
  }
  return items;
}

// Order: opaque, then cutout, then blended; groups nearest first (blended: farthest first);
// within a group, batches nearest first, each batch's instances together so that they become
// one instanced command. Near-to-far lets the depth test reject hidden fragments early, and
// opaque first lets it reject cards behind walls and hills.
void sort_items(std::vector<Item>& items) {
  // The nearest distances of each group and batch, found once, so the comparison is plain.
  std::map<std::tuple<uint32_t, uint32_t, uint32_t>, float> group_near;
  std::map<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>, float> batch_near;
  for (const Item& it : items) {
    auto [g, fresh_g] = group_near.emplace(it.group(), it.distance);
    if (!fresh_g) g->second = std::min(g->second, it.distance);
    auto [b, fresh_b] = batch_near.emplace(std::tuple_cat(it.group(), std::tuple{it.batch}), it.distance);
    if (!fresh_b) b->second = std::min(b->second, it.distance);
  }
  for (Item& it : items) {
    it.group_near = group_near.at(it.group());
    it.batch_near = batch_near.at(std::tuple_cat(it.group(), std::tuple{it.batch}));
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    if (a.mode != b.mode) return a.mode < b.mode;
    const bool ba = a.mode == pack::AlphaMode::Blend;
    const auto ka = a.group(), kb = b.group();
    if (ka != kb) return a.group_near != b.group_near ? (ba ? a.group_near > b.group_near : a.group_near < b.group_near) : ka < kb;
    if (a.batch != b.batch)
      return a.batch_near != b.batch_near ? (ba ? a.batch_near > b.batch_near : a.batch_near < b.batch_near) : a.batch < b.batch;
    return a.distance < b.distance;
  });
}

}  // namespace

void DrawList::gather(const std::map<std::string, GpuPack>& packs, const DrawView& view) {
  counts_ = DrawCounts{};
  groups_.clear();
  std::vector<Item> items = collect(packs, view, counts_);
  sort_items(items);

  std::vector<InstanceRecord> records;
  std::vector<DrawCommand> commands;
  records.reserve(items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    const Item& it = items[i];
    const bool new_group = i == 0 || items[i - 1].group() != it.group();
    if (new_group) groups_.push_back({it.gpu, it.geometry, it.material, it.mode, commands.size(), 0, 0});
    if (!new_group && items[i - 1].batch == it.batch) {
      commands.back().instance_count++;
    } else {
      const pack::Batch& b = it.gpu->batches[it.batch];
      commands.push_back({b.index_count, 1, b.first_index, GLint(b.base_vertex), GLuint(records.size())});
      groups_.back().command_count++;
    }
    records.push_back(it.record);
    const uint64_t triangles = it.gpu->batches[it.batch].index_count / 3;
    groups_.back().triangles += triangles;
    counts_.triangles += triangles;
  }

  gl::ensure_stream_buffer(instances_, instances_cap_, GLsizeiptr(records.size() * sizeof(InstanceRecord)));
  gl::ensure_stream_buffer(indirect_, indirect_cap_, GLsizeiptr(commands.size() * sizeof(DrawCommand)));
  glNamedBufferSubData(instances_.id(), 0, GLsizeiptr(records.size() * sizeof(InstanceRecord)), records.data());
  glNamedBufferSubData(indirect_.id(), 0, GLsizeiptr(commands.size() * sizeof(DrawCommand)), commands.data());
}

}  // namespace meadow::view
