// The trees pack: each tree prototype with its LODs (and its far form), and every tree of the
// forest as an instance of one, with its wind phase.
#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <set>

#include "builder.h"
#include "materials.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace meadow::cook {

namespace {

float wind_phase_of(glm::vec3 p) {
  // Deterministic, spatially uncorrelated phase: neighbouring trees do not sway in step.
  uint32_t h = uint32_t(int32_t(std::floor(p.x * 10))) * 73856093u ^ uint32_t(int32_t(std::floor(p.z * 10))) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return float(h % 10000) / 10000.0f * 6.2831853f;
}

bool listed(const std::vector<std::string>& list, const std::string& o) {
  return std::find(list.begin(), list.end(), o) != list.end();
}

class TreesBuilder {
 public:
  TreesBuilder(const SceneDesc& scene, const CookSettings& st, Built& b)
      : scene_(scene), st_(st), b_(b), materials_(b, st), protos_(scene.prototypes.size()) {}

  void run() {
    pack::PackBuilder pack(pack::PackKind::Trees);
    {
      Stage s(b_.report, "import");
      if (!import_prototypes()) return;
    }
    {
      Stage s(b_.report, "textures");  // before geometry: see process_options
      materials_.cook();
    }
    {
      Stage s(b_.report, "optimize");
      for (Proto& p : protos_)
        for (size_t k = 0; k < p.triangles.size(); ++k)
          p.processed.push_back(
              process_mesh(std::move(p.triangles[k]), process_options(st_, materials_.alpha_mode(p.materials[k]))));
    }
    std::vector<BatchGroup> groups;
    std::vector<std::string> names;
    {
      Stage s(b_.report, "lod");
      make_lods(groups, names);
    }
    {
      Stage s(b_.report, "encode");
      b_.report.geometry = write_geometry(pack, std::move(groups), names, st_.compress, st_.jobs);
    }
    {
      Stage s(b_.report, "instances");
      write_instances(pack);
    }
    {
      Stage s(b_.report, "textures");
      materials_.write(pack);
    }
    finish(pack, b_, st_.jobs);
  }

 private:
  // A prototype's triangles per (far form?, material), then optimized.
  struct Proto {
    std::vector<Triangles> triangles;
    std::vector<uint32_t> materials;
    std::vector<bool> far;  // the far form's
    std::vector<ProcessedMesh> processed;
  };

  // Every prototype's source imported once; false when the pack cannot be built.
  bool import_prototypes() {
    std::map<fs::path, SourceModel> sources;
    for (size_t p = 0; p < scene_.prototypes.size(); ++p) {
      const TreePrototypeDesc& proto = scene_.prototypes[p];
      auto it = sources.find(proto.source);
      if (it == sources.end()) {
        SourceModel m;
        if (!import_model(proto.source, m, b_.diags)) {
          b_.ok = false;
          return false;
        }
        b_.inputs.insert(b_.inputs.end(), m.inputs.begin(), m.inputs.end());
        it = sources.emplace(proto.source, std::move(m)).first;
      }
      gather(proto, it->second, protos_[p]);
    }
    if (b_.diags.has_errors()) b_.ok = false;
    return b_.ok;
  }

  // The objects of `proto` from its source, by material: the far form's kept apart, even in a
  // material the tree itself uses, since they become another LOD.
  void gather(const TreePrototypeDesc& proto, const SourceModel& m, Proto& out) {
    std::map<std::pair<bool, uint32_t>, Triangles> by_material;
    std::set<std::string> found;
    for (const SourceNode& node : m.nodes) {
      const std::string& obj = node.name.empty() ? m.meshes[node.mesh].name : node.name;
      const bool far = listed(proto.far_objects, obj);
      if (!far && !proto.objects.empty() && !listed(proto.objects, obj)) continue;
      found.insert(obj);
      const SourceMaterial& sm = m.materials[m.meshes[node.mesh].material];
      auto [mi, fresh] = material_index_.emplace(proto.source.string() + "|" + sm.name, 0);
      if (fresh) mi->second = materials_.add(sm);
      append_node(m, node, glm::mat4(1.0f), by_material[{far, mi->second}]);
    }
    for (const auto* wanted : {&proto.objects, &proto.far_objects})
      for (const std::string& o : *wanted)
        if (!found.count(o))
          b_.diags.error(scene_.file.string(), 0,
                         "tree prototype '" + proto.name + "': object '" + o + "' is not in " + proto.source.string());
    if (by_material.empty() || by_material.begin()->first.first) {
      b_.diags.error(scene_.file.string(), 0, "tree prototype '" + proto.name + "' has no triangles" +
                                                  (by_material.empty() ? "" : " but its far form's"));
      b_.ok = false;
      return;
    }
    for (auto& [key, tri] : by_material) {
      out.triangles.push_back(std::move(tri));
      out.materials.push_back(key.second);
      out.far.push_back(key.first);
    }
  }

  // Tree prototypes are small; each must fit 16-bit indices with its LODs sharing vertices.
  // Three LODs: the tree, half its triangles, and then its far form where it has one (a
  // crossed pair costs a few triangles and a little fill, where the tree's simplified card
  // soup still costs layers of alpha-tested overdraw), else a fifth of its triangles.
  std::vector<BatchGroup> lods_of(uint32_t index, Proto& p) const {
    std::vector<BatchGroup> out;
    const bool has_far = std::find(p.far.begin(), p.far.end(), true) != p.far.end();
    for (size_t k = 0; k < p.processed.size(); ++k) {
      ProcessedMesh& pm = p.processed[k];
      BatchGroup g;
      g.mesh = index;
      g.material = p.materials[k];
      if (p.far[k]) {
        g.lods.resize(2);  // nothing at LODs 0 and 1
        g.lods.push_back(Lod{pm.indices, 0.0f, false});
      } else {
        Lod l1 = simplify_lod(pm, 0.5f, 0.02f);
        g.lods.push_back(Lod{pm.indices, 0.0f, false});
        g.lods.push_back(std::move(l1));
        if (!has_far) g.lods.push_back(simplify_lod(pm, 0.2f, 0.08f));
      }
      g.vertices = pm.vertices;
      out.push_back(std::move(g));
    }
    return out;
  }

  // Every prototype's LODs (in parallel), reported and gathered in prototype order.
  void make_lods(std::vector<BatchGroup>& groups, std::vector<std::string>& names) {
    std::vector<std::vector<BatchGroup>> out(protos_.size());
    parallel_for(protos_.size(), st_.jobs, [&](size_t p) { out[p] = lods_of(uint32_t(p), protos_[p]); });
    for (size_t p = 0; p < protos_.size(); ++p) {
      names.push_back(scene_.prototypes[p].name);
      std::vector<LodReport> lr(3);
      for (size_t k = 0; k < out[p].size(); ++k) {
        b_.report.mesh.accumulate(protos_[p].processed[k].stats);
        for (uint32_t l = 0; l < out[p][k].lods.size(); ++l) {
          lr[l].lod = l;
          lr[l].triangles += out[p][k].lods[l].indices.size() / 3;
          lr[l].error = std::max(lr[l].error, out[p][k].lods[l].error);
          lr[l].sloppy |= out[p][k].lods[l].sloppy;
          lr[l].far_form |= protos_[p].far[k] && !out[p][k].lods[l].indices.empty();
        }
        groups.push_back(std::move(out[p][k]));
      }
      b_.report.lods[scene_.prototypes[p].name] = lr;
    }
  }

  // Each tree: its prototype's box placed, its wind phase and the scene's wind strength.
  void write_instances(pack::PackBuilder& pack) {
    std::vector<glm::vec3> lo(protos_.size(), glm::vec3(INFINITY)), hi(protos_.size(), glm::vec3(-INFINITY));
    for (size_t p = 0; p < protos_.size(); ++p)
      for (const ProcessedMesh& pm : protos_[p].processed)
        for (const Vertex& v : pm.vertices) {
          lo[p] = glm::min(lo[p], v.position);
          hi[p] = glm::max(hi[p], v.position);
        }
    std::vector<pack::Instance> rows;
    for (const TreeInstanceDesc& t : scene_.trees) {
      const glm::mat4 m = glm::translate(glm::mat4(1.0f), t.position) * glm::mat4_cast(t.rotation) *
                          glm::scale(glm::mat4(1.0f), t.scale);
      pack::Instance in = place_instance(t.prototype, m, lo[t.prototype], hi[t.prototype]);
      in.params[0] = t.wind_phase ? *t.wind_phase : wind_phase_of(t.position);
      in.params[1] = scene_.wind_strength;
      rows.push_back(in);
    }
    pack.add_table<pack::Instance>(rows);
    b_.report.instances = rows.size();
  }

  const SceneDesc& scene_;
  const CookSettings& st_;
  Built& b_;
  MaterialTable materials_;
  std::map<std::string, uint32_t> material_index_;
  std::vector<Proto> protos_;
};

}  // namespace

// A scene's trees group: the prototypes, the trees and the scene's wind (scene.cpp adds the
// wind to trees_json, since every instance carries its strength).
const PackBuilderSpec kTreesPack{
    pack::PackKind::Trees,
    [](const SceneDesc* scene) { return scene != nullptr && !scene->prototypes.empty(); },
    [](const SceneDesc* scene, const CookSettings&) { return scene->trees_json; },
    [](const SceneDesc* scene, const CookSettings& st) {
      Built b;
      b.report.file = pack::pack_file_name(pack::PackKind::Trees);
      TreesBuilder(*scene, st, b).run();
      return b;
    }};

}  // namespace meadow::cook
