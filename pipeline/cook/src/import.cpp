// Which importer reads a model, and the loading of the OBJ importer's module.
#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <span>
#include <unordered_map>

#include "meadow/cook/file_io.h"
#include "meadow/cook/source.h"
#include "obj_module.h"

namespace fs = std::filesystem;

namespace meadow::cook {

namespace {

struct PositionHash {
  size_t operator()(const glm::vec3& p) const {
    const glm::vec3 q = p + glm::vec3(0.0f);  // -0 and 0 are one position: hash them alike
    uint32_t b[3];
    std::memcpy(b, &q, sizeof b);
    return size_t(b[0]) * 73856093u ^ size_t(b[1]) * 19349663u ^ size_t(b[2]) * 83492791u;
  }
};

struct ObjModule {
  ObjImportFn import = nullptr;
  std::string error;  // why it could not be loaded
};

// Where the module may be: MEADOW_OBJ_IMPORTER (a file), beside the running program, and
// where this build put it.
std::vector<fs::path> module_candidates() {
  std::vector<fs::path> out;
  if (const char* env = std::getenv("MEADOW_OBJ_IMPORTER"); env && *env) return {fs::path(env)};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back(exe.parent_path() / kObjModuleFile);
  out.push_back(fs::path(MEADOW_OBJ_MODULE_DIR) / kObjModuleFile);
  return out;
}

const ObjModule& obj_module() {
  static const ObjModule module = [] {
    ObjModule m;
    std::string tried;
    for (const fs::path& p : module_candidates()) {
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) {
        tried += (tried.empty() ? "" : ", ") + p.string();
        continue;
      }
      void* handle = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        const char* why = ::dlerror();
        m.error = "cannot load the OBJ importer " + p.string() + ": " + (why ? why : "unknown error");
        return m;
      }
      auto build = reinterpret_cast<ObjBuildFn>(::dlsym(handle, "meadow_obj_module_build"));
      auto import = reinterpret_cast<ObjImportFn>(::dlsym(handle, "meadow_obj_import"));
      if (!build || !import || std::string(build()) != obj_module_build()) {
        m.error = "the OBJ importer " + p.string() + " is from another build of Meadow (" +
                  (build ? build() : "no build identity") + ", this cooker is " + obj_module_build() + ")";
        ::dlclose(handle);
        return m;
      }
      m.import = import;  // kept loaded for the life of the process
      return m;
    }
    m.error = std::string("cannot find the OBJ importer ") + kObjModuleFile + " (looked for " + tried +
              "; MEADOW_OBJ_IMPORTER names it)";
    return m;
  }();
  return module;
}

}  // namespace

bool import_obj(const fs::path& path, SourceModel& out, Diagnostics& diags) {
  const ObjModule& m = obj_module();
  if (!m.import) {
    diags.error(path.string(), 0, m.error);
    return false;
  }
  return m.import(&path, &out, &diags);
}

std::vector<bool> open_parts(std::span<const SourceMesh* const> parts) {
  // Corners at one position are one vertex (the importer may give each corner its own), across
  // the parts: an object that OBJ splits by material is closed or open as a whole.
  std::unordered_map<glm::vec3, uint32_t, PositionHash> id;
  struct Edge {
    uint32_t count = 0;
    uint32_t part = 0;  // of its first triangle
  };
  std::unordered_map<uint64_t, Edge> edges;
  for (uint32_t p = 0; p < parts.size(); ++p) {
    const SourceMesh& mesh = *parts[p];
    std::vector<uint32_t> vertex(mesh.positions.size());
    for (size_t v = 0; v < mesh.positions.size(); ++v)
      vertex[v] = id.try_emplace(mesh.positions[v], uint32_t(id.size())).first->second;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = mesh.indices[t + size_t(k)], b = mesh.indices[t + size_t((k + 1) % 3)];
        if (a >= vertex.size() || b >= vertex.size()) continue;
        const uint32_t va = vertex[a], vb = vertex[b];
        if (va == vb) continue;  // a degenerate triangle's collapsed edge
        Edge& e = edges[uint64_t(std::min(va, vb)) << 32 | std::max(va, vb)];
        if (e.count++ == 0) e.part = p;
      }
  }
  std::vector<bool> open(parts.size(), false);
  for (const auto& [key, e] : edges)
    if (e.count == 1) open[e.part] = true;
  return open;
}

bool is_open_surface(const SourceMesh& mesh) {
  const SourceMesh* one = &mesh;
  return open_parts(std::span(&one, 1))[0];
}

void double_side_open_surfaces(SourceModel& model) {
  // The parts of one object: the meshes its nodes (one per material) place.
  std::map<std::string, std::vector<uint32_t>> objects;
  std::vector<bool> placed(model.meshes.size(), false);
  for (const SourceNode& n : model.nodes)
    if (n.mesh < model.meshes.size() && !placed[n.mesh]) {
      objects[n.name].push_back(n.mesh);
      placed[n.mesh] = true;
    }
  std::vector<std::vector<uint32_t>> groups;
  for (auto& [name, meshes] : objects) groups.push_back(std::move(meshes));
  for (uint32_t m = 0; m < model.meshes.size(); ++m)
    if (!placed[m]) groups.push_back({m});
  for (const std::vector<uint32_t>& g : groups) {
    std::vector<const SourceMesh*> parts;
    for (uint32_t m : g) parts.push_back(&model.meshes[m]);
    const std::vector<bool> open = open_parts(parts);
    for (size_t i = 0; i < g.size(); ++i) {
      const uint32_t material = model.meshes[g[i]].material;
      if (!open[i] || material >= model.materials.size() || model.materials[material].double_sided) continue;
      model.materials[material].double_sided = model.materials[material].double_sided_inferred = true;
    }
  }
}

bool import_model(const fs::path& path, SourceModel& out, Diagnostics& diags) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return import_obj(path, out, diags);
  if (ext == ".gltf" || ext == ".glb") return import_gltf(path, out, diags);
  diags.error(path.string(), 0, "unknown model format '" + ext + "' (expected .obj, .gltf or .glb)");
  return false;
}

}  // namespace meadow::cook
