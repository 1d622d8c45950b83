// The static pack of a scene (terrain and buildings, tiled, with the ground's heightfield) and
// the model pack of a single model: both are build_merged's geometry.
#include <algorithm>
#include <set>

#include "builder.h"
#include "meadow/cook/ground.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace meadow::cook {

namespace {

// The heightfield of the scene's ground objects (groups.static.ground), written to `pack`. An
// object named there that no source holds is an error naming it.
void build_ground(const std::vector<SourceModel>& models, const SceneDesc& scene, pack::PackBuilder& pack, Built& b) {
  Stage s(b.report, "ground");
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  std::set<std::string> found;
  for (const SourceModel& m : models)
    for (const SourceNode& node : m.nodes) {
      const std::string& name = node.name.empty() ? m.meshes[node.mesh].name : node.name;
      if (std::find(scene.ground_objects.begin(), scene.ground_objects.end(), name) == scene.ground_objects.end()) continue;
      found.insert(name);
      Triangles tri;
      append_node(m, node, glm::mat4(1.0f), tri);
      const uint32_t base = uint32_t(positions.size());
      for (const Vertex& v : tri.vertices) positions.push_back(v.position);
      for (uint32_t i : tri.indices) indices.push_back(base + i);
    }
  std::string sources;
  for (const SourceModel& m : models) sources += (sources.empty() ? "" : ", ") + m.path.filename().string();
  for (size_t i = 0; i < scene.ground_objects.size(); ++i)
    if (!found.count(scene.ground_objects[i]))
      b.diags.error(scene.file.string(), 0, "at /groups/static/ground/" + std::to_string(i) + ": no object named '" +
                                                scene.ground_objects[i] + "' in the static sources (" + sources + ")");
  if (b.diags.has_errors()) {
    b.ok = false;
    return;
  }
  GroundField field = bake_ground(positions, indices);
  if (field.grid.columns == 0) {
    b.diags.warn(scene.file.string(), 0, "the ground objects have no surface seen from above: the camera is kept in its "
                                         "bounds alone");
    return;
  }
  pack.add_ground(field.grid, field.heights);
  b.report.notes.push_back("ground: " + std::to_string(field.grid.columns) + "x" + std::to_string(field.grid.rows) +
                           " samples every " + std::to_string(field.grid.cell_size) + " m");
}


// Static geometry from `sources`; with `scene`, also the heightfield of its ground objects.
Built build_static(const std::vector<fs::path>& sources, const CookSettings& st, pack::PackKind kind, float tile,
                   const SceneDesc* scene) {
  Built b;
  b.report.file = pack::pack_file_name(kind);
  std::vector<SourceModel> models;
  {
    Stage s(b.report, "import");
    if (!import_all(sources, models, b)) {
      b.ok = false;
      return b;
    }
  }
  pack::PackBuilder pack(kind);
  if (scene && !scene->ground_objects.empty()) {
    build_ground(models, *scene, pack, b);
    if (!b.ok) return b;
  }
  build_merged(models, tile, st, pack, b);
  finish(pack, b, st.jobs);
  return b;
}

}  // namespace

// A model: the file itself, by its absolute path (its bytes are stamped as an input).
const PackBuilderSpec kModelPack{
    pack::PackKind::Model,
    [](const SceneDesc* scene) { return scene == nullptr; },
    [](const SceneDesc*, const CookSettings& st) {
      return json{{"model", fs::absolute(st.input).lexically_normal().string()}};
    },
    [](const SceneDesc*, const CookSettings& st) {
      return build_static({st.input}, st, pack::PackKind::Model, 0.0f, nullptr);
    }};

// A scene's static group: its sources and ground objects, as groups.static holds them (the
// tile size is a setting, in every key).
const PackBuilderSpec kStaticPack{
    pack::PackKind::Static,
    [](const SceneDesc* scene) { return scene != nullptr; },
    [](const SceneDesc* scene, const CookSettings&) { return scene->static_json; },
    [](const SceneDesc* scene, const CookSettings& st) {
      return build_static(scene->static_sources, st, pack::PackKind::Static, st.static_tile_size, scene);
    }};

}  // namespace meadow::cook
