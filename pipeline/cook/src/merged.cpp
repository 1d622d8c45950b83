// Static-like geometry, merged and tiled (build_merged in builder.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "builder.h"
#include "materials.h"

namespace meadow::cook {

namespace {

// Where a static triangle goes: the tile of its centre, on a grid that coarsens away from the
// world's centre. Level 0 has tiles of `tile` metres out to 4 tiles from the centre (a 100 m
// valley stays as it always was); each level beyond doubles the tile and the reach, so a world
// of kilometres is a few hundred tiles, not tens of thousands, and each far tile holds about as
// much of the view as a near one.
struct TileKey {
  int level, x, z;
  auto operator<=>(const TileKey&) const = default;
};
TileKey tile_of(glm::vec3 c, float tile) {
  const float reach = std::max(std::abs(c.x), std::abs(c.z));
  int level = 0;
  float size = tile;
  while (level < 20 && reach >= size * 4.0f) {
    ++level;
    size *= 2.0f;
  }
  return {level, int(std::clamp(std::floor(c.x / size), -1e6f, 1e6f)), int(std::clamp(std::floor(c.z / size), -1e6f, 1e6f))};
}
std::string tile_name(const TileKey& k) {
  const std::string xz = std::to_string(k.x) + "_" + std::to_string(k.z);
  return k.level == 0 ? "tile_" + xz : "tile_L" + std::to_string(k.level) + "_" + xz;
}

// One build_merged: the sources sorted into buckets of (tile, material) and shared meshes,
// each optimized, then written as batches (and instances of the shared meshes).
class Merger {
 public:
  Merger(const std::vector<SourceModel>& models, float tile, const CookSettings& st, Built& b,
         const std::vector<std::string>& model_meshes)
      : models_(models), tile_(tile), st_(st), b_(b), materials_(b, st), model_meshes_(model_meshes) {}

  // The meshes' names, in the pack's order.
  std::vector<std::string> run(pack::PackBuilder& pack) {
    {
      Stage s(b_.report, "merge");
      if (tile_ <= 0) size_model();
      for (size_t i = 0; i < models_.size(); ++i) {
        // A named model's mesh: the first of its name's, at a tile of its own (x: its index).
        if (!model_meshes_.empty())
          group_ = int(std::find(model_meshes_.begin(), model_meshes_.end(), model_meshes_[i]) - model_meshes_.begin());
        collect(models_[i]);
      }
    }
    {
      // Textures before geometry: cutout inferred from a texture's alpha decides how that
      // material's triangles are ordered.
      Stage s(b_.report, "textures");
      materials_.cook();
    }
    {
      Stage s(b_.report, "optimize");
      optimize();
    }
    if (!make_groups()) return {};
    {
      Stage s(b_.report, "encode");
      b_.report.geometry = write_geometry(pack, std::move(groups_), mesh_names_, st_.compress, st_.jobs, max_step_);
      if (!instances_.empty()) pack.add_table<pack::Instance>(instances_);
      b_.report.instances = instances_.size();
    }
    Stage s(b_.report, "textures");
    materials_.write(pack);
    return mesh_names_;
  }

 private:
  // A mesh placed by several nodes: one mesh in its own space, an instance per node.
  struct Shared {
    const SourceModel* model;
    uint32_t mesh, material;
    std::vector<const SourceNode*> nodes;
  };

  // Tiled scenes store positions on a world grid: the largest power of two metres within
  // max_step near the centre, and twice as coarse at each tile level further out (the step
  // stays a fixed fraction of the tile, and of the distance it is seen from).
  float level_step(int level) const { return std::ldexp(base_step_, level); }
  // The coarsest step a batch of a tile at this level is stored with (a model: its own step).
  float batch_step(int level) const { return tiled_ ? level_step(level) : max_step_; }

  // A single model: one tile, and a position step from its size.
  void size_model() {
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const SourceModel& m : models_)
      for (const SourceNode& node : m.nodes)
        for (const glm::vec3& p : m.meshes[node.mesh].positions) {
          glm::vec3 w = glm::vec3(node.transform * glm::vec4(p, 1.0f));
          lo = glm::min(lo, w);
          hi = glm::max(hi, w);
        }
    // A model is viewed whole: one tile, so no mesh is cut at tile borders.
    tile_ = std::numeric_limits<float>::max();
    // Units are unknown: positions keep 1/16384 of the model's size, as gltfpack's default.
    max_step_ = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-6f}) / 16383.0f;
  }

  // One model's materials (merged by name across sources), shared meshes and buckets.
  void collect(const SourceModel& m) {
    std::vector<uint32_t> remap(m.materials.size());
    for (size_t i = 0; i < m.materials.size(); ++i) {
      auto [it, fresh] = material_index_.emplace(m.materials[i].name, 0);
      if (fresh) it->second = materials_.add(m.materials[i]);
      remap[i] = it->second;
    }
    std::vector<std::vector<const SourceNode*>> users(m.meshes.size());
    for (const SourceNode& node : m.nodes) users[node.mesh].push_back(&node);
    // A named model's meshes all move with it: none is shared by instances.
    for (uint32_t mi = 0; mi < m.meshes.size() && model_meshes_.empty(); ++mi)
      if (users[mi].size() >= 2) shared_.push_back({&m, mi, remap[m.meshes[mi].material], users[mi]});
    for (const SourceNode& node : m.nodes)
      if (users[node.mesh].size() < 2 || !model_meshes_.empty()) bucket(m, node, remap[m.meshes[node.mesh].material]);
  }

  // A node placed once: its world-space triangles into the buckets of their tiles.
  void bucket(const SourceModel& m, const SourceNode& node, uint32_t mat) {
    if (!tiled_) {
      // One tile (a model, the balloon): the node goes into it as it is, straight from the
      // source (a node without a triangle adds nothing). It must not be cut at the origin by
      // floor(-x / huge) == -1.
      if (m.meshes[node.mesh].indices.size() >= 3) append_node(m, node, glm::mat4(1.0f), buckets_[{{0, group_, 0}, mat}]);
      return;
    }
    Triangles tri;
    append_node(m, node, glm::mat4(1.0f), tri);
    // Tiles store positions on the world's grid of their level (see level_step): each
    // vertex goes onto the grid one level coarser than its own place, so that it is exactly
    // representable in every tile that may hold a triangle of it, and tiles meet seamlessly.
    for (Vertex& v : tri.vertices) {
      const float grid = level_step(tile_of(v.position, tile_).level + 1);
      v.position = glm::round(v.position / grid) * grid;
    }
    // Each triangle goes to the tile of its centre.
    std::vector<TileKey> tiles(tri.indices.size() / 3);
    bool one_tile = true;
    for (size_t t = 0; t + 2 < tri.indices.size(); t += 3) {
      glm::vec3 c = (tri.vertices[tri.indices[t]].position + tri.vertices[tri.indices[t + 1]].position +
                     tri.vertices[tri.indices[t + 2]].position) / 3.0f;
      tiles[t / 3] = tile_of(c, tile_);
      one_tile = one_tile && tiles[t / 3] == tiles[0];
    }
    if (tiles.empty()) return;
    if (one_tile) {
      // The whole node in one tile: its indexed vertices go in as they are.
      Triangles& dst = buckets_[{tiles[0], mat}];
      if (!tri.has_normals) dst.has_normals = false;
      const uint32_t base = uint32_t(dst.vertices.size());
      dst.vertices.insert(dst.vertices.end(), tri.vertices.begin(), tri.vertices.end());
      for (size_t t = 0; t + 2 < tri.indices.size(); t += 3)
        for (int k = 0; k < 3; ++k) dst.indices.push_back(base + tri.indices[t + k]);
      return;
    }
    for (size_t t = 0; t + 2 < tri.indices.size(); t += 3) {
      Triangles& dst = buckets_[{tiles[t / 3], mat}];
      if (!tri.has_normals) dst.has_normals = false;
      for (int k = 0; k < 3; ++k) {
        dst.indices.push_back(uint32_t(dst.vertices.size()));
        dst.vertices.push_back(tri.vertices[tri.indices[t + k]]);
      }
    }
  }

  ProcessOptions options(uint32_t material, int level) const {
    ProcessOptions o = process_options(st_, materials_.alpha_mode(material));
    o.position_step = batch_step(level);
    o.world_grid = tiled_;
    return o;
  }

  // Every bucket, then every shared mesh, optimized and split (processed_, in that order).
  void optimize() {
    for (auto& [k, v] : buckets_) keys_.push_back(k);
    processed_.resize(keys_.size() + shared_.size());
    // The largest meshes first, so that no thread is left with a large one while the others
    // have finished (results go by index: the order changes no byte).
    std::vector<size_t> corners(processed_.size()), order(processed_.size());
    for (size_t i = 0; i < processed_.size(); ++i) {
      const Shared* sh = i < keys_.size() ? nullptr : &shared_[i - keys_.size()];
      corners[i] = sh ? sh->model->meshes[sh->mesh].indices.size() : buckets_[keys_[i]].indices.size();
    }
    std::iota(order.begin(), order.end(), size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return corners[a] > corners[b]; });
    const bool parallel_largest = largest_bounds_stage(corners, order);
    parallel_for(order.size(), st_.jobs, [&](size_t k) {
      const size_t i = order[k];
      auto process = [&](Triangles tri, ProcessOptions o) {
        o.parallel_orders = k == 0 && parallel_largest;
        processed_[i] = split_mesh(process_mesh(std::move(tri), o));
      };
      if (i < keys_.size()) {
        process(std::move(buckets_[keys_[i]]), options(keys_[i].second, keys_[i].first.level));
      } else {
        const Shared& sh = shared_[i - keys_.size()];
        SourceNode local;
        local.mesh = sh.mesh;
        Triangles tri;
        append_node(*sh.model, local, glm::mat4(1.0f), tri);
        process(std::move(tri), options(sh.material, 0));
      }
    });
  }

  // Whether the largest mesh (order[0]) alone outlasts the other threads' share of the rest,
  // and is large enough that a thread of its own for one candidate order pays: then it makes
  // its two orders on two threads (2CylinderEngine's largest mesh holds 59% of its corners).
  bool largest_bounds_stage(const std::vector<size_t>& corners, const std::vector<size_t>& order) const {
    if (st_.jobs < 2 || order.empty()) return false;
    constexpr size_t kMinCorners = 3 * 16384;
    const size_t largest = corners[order[0]];
    size_t rest = 0;
    for (size_t k = 1; k < order.size(); ++k) rest += corners[order[k]];
    return largest >= kMinCorners && largest * (st_.jobs - 1) > rest;
  }

  void add_groups(std::vector<ProcessedMesh>& pieces, uint32_t mesh, uint32_t mat, int level) {
    for (ProcessedMesh& pm : pieces) {
      if (pm.indices.empty()) continue;
      b_.report.mesh.accumulate(pm.stats);
      BatchGroup g;
      g.mesh = mesh;
      g.material = mat;
      g.position_step = batch_step(level);
      g.world_grid = tiled_;
      g.vertices = std::move(pm.vertices);
      g.lods.push_back(Lod{std::move(pm.indices), 0.0f, false});
      groups_.push_back(std::move(g));
    }
  }

  // A mesh per tile, then a mesh per shared mesh with its instances; false (an error) when
  // nothing drawable is left.
  bool make_groups() {
    std::map<TileKey, uint32_t> tile_mesh;
    for (size_t i = 0; i < keys_.size(); ++i) {
      const auto& [key, mat] = keys_[i];
      if (processed_[i].empty() || processed_[i][0].indices.empty()) continue;  // all degenerate
      auto [it, fresh] = tile_mesh.emplace(key, uint32_t(mesh_names_.size()));
      if (fresh) mesh_names_.push_back(model_meshes_.empty() ? tile_name(key) : model_meshes_[size_t(key.x)]);
      add_groups(processed_[i], it->second, mat, key.level);
    }
    for (size_t k = 0; k < shared_.size(); ++k) add_shared(shared_[k], processed_[keys_.size() + k]);
    // Counted here, over every piece: pieces left empty are not added as groups.
    b_.report.mesh.dropped_triangles = 0;
    for (const auto& pieces : processed_)
      if (!pieces.empty()) b_.report.mesh.dropped_triangles += pieces[0].stats.dropped_triangles;
    const std::string label = models_.size() == 1 ? models_[0].path.string() : b_.report.file;
    if (b_.report.mesh.dropped_triangles)
      b_.diags.warn(label, 0, std::to_string(b_.report.mesh.dropped_triangles) +
                                  " triangles with non-finite positions were dropped");
    if (groups_.empty()) {
      b_.diags.error(label, 0, "no drawable triangles are left (all were degenerate or non-finite)");
      b_.ok = false;
      return false;
    }
    return true;
  }

  void add_shared(const Shared& sh, std::vector<ProcessedMesh>& pieces) {
    if (pieces.empty() || pieces[0].indices.empty()) return;
    const uint32_t mesh = uint32_t(mesh_names_.size());
    const std::string& name = sh.model->meshes[sh.mesh].name;
    mesh_names_.push_back(name.empty() ? "mesh" + std::to_string(mesh) : name);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const ProcessedMesh& pm : pieces)
      for (const Vertex& v : pm.vertices) {
        lo = glm::min(lo, v.position);
        hi = glm::max(hi, v.position);
      }
    for (const SourceNode* node : sh.nodes) instances_.push_back(place_instance(mesh, node->transform, lo, hi));
    add_groups(pieces, mesh, sh.material, 0);
  }

  const std::vector<SourceModel>& models_;
  float tile_;
  const CookSettings& st_;
  Built& b_;
  MaterialTable materials_;
  // Fixed before size_model() can change tile_ and max_step_ (a model: not tiled).
  const bool tiled_ = tile_ > 0 && tile_ < 1e30f;
  const std::vector<std::string>& model_meshes_;  // one name a model, or empty
  int group_ = 0;  // the model being collected's tile x, when its models are named
  float max_step_ = 0.001f;  // metres
  const float base_step_ = std::exp2(std::floor(std::log2(max_step_)));
  std::map<std::string, uint32_t> material_index_;
  std::map<std::pair<TileKey, uint32_t>, Triangles> buckets_;  // (tile, material)
  std::vector<Shared> shared_;
  std::vector<std::pair<TileKey, uint32_t>> keys_;  // of buckets_, in order
  std::vector<std::vector<ProcessedMesh>> processed_;  // per key, then per shared mesh
  std::vector<BatchGroup> groups_;
  std::vector<std::string> mesh_names_;
  std::vector<pack::Instance> instances_;
};

}  // namespace

std::vector<std::string> build_merged(const std::vector<SourceModel>& models, float tile, const CookSettings& st,
                                      pack::PackBuilder& pack, Built& b, const std::vector<std::string>& model_meshes) {
  return Merger(models, tile, st, b, model_meshes).run(pack);
}

}  // namespace meadow::cook
