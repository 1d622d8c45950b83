// What the pack builders share (builder.h).
#include "builder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

#include "meadow/cook/file_io.h"
#include "meadow/cook/source.h"
#include "meadow/cook/texture.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace meadow::cook {

std::string hex(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

void parallel_for(size_t n, unsigned jobs, const std::function<void(size_t)>& f) {
  if (jobs <= 1 || n <= 1) {
    for (size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::min<size_t>(jobs, n); ++t)
    pool.emplace_back([&] {
      for (size_t i; (i = next++) < n;) f(i);
    });
  for (auto& t : pool) t.join();
}

Stage::~Stage() {
  const double sec = since(t_);
  for (auto& [name, total] : r_.stage_seconds)
    if (name == name_) {
      total += sec;
      return;
    }
  r_.stage_seconds.emplace_back(name_, sec);
}

void finish(pack::PackBuilder& pack, Built& b, unsigned jobs) {
  Stage s(b.report, "validate");
  b.bytes = pack.serialize();
  // The writer computed every checksum a moment ago: the self-check is of structure,
  // references and payloads, without copying the pack or hashing it again.
  pack::ReadOptions options;
  options.verify_checksums = false;
  options.payload_jobs = jobs;
  auto check = pack::Pack::view(b.bytes, options);
  if (!check) {
    // The cooker produced a pack its own reader refuses: a bug, reported as one.
    b.diags.error(b.report.file, 0, "internal error: the cooked pack does not validate: " + check.error().describe());
    b.ok = false;
    return;
  }
  b.report.bytes = b.bytes.size();
  b.report.content_hash = check->header().content_hash;
  mesh_bounds(*check, b.bounds_lo, b.bounds_hi);
}

void mesh_bounds(const pack::Pack& p, glm::vec3& lo, glm::vec3& hi) {
  lo = glm::vec3(INFINITY);
  hi = glm::vec3(-INFINITY);
  for (const pack::Mesh& m : p.table<pack::Mesh>())
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], m.bounds.min[c]);
      hi[c] = std::max(hi[c], m.bounds.max[c]);
    }
  if (lo.x > hi.x) lo = hi = glm::vec3(0);
}

void append_node(const SourceModel& m, const SourceNode& node, const glm::mat4& extra, Triangles& out) {
  const SourceMesh& mesh = m.meshes[node.mesh];
  const glm::mat4 xf = extra * node.transform;
  const glm::mat3 nxf = glm::transpose(glm::inverse(glm::mat3(xf)));
  const bool flip = glm::determinant(glm::mat3(xf)) < 0;
  const uint32_t base = uint32_t(out.vertices.size());
  // Grown once (resize grows the capacity geometrically), then written in place.
  out.vertices.resize(base + mesh.positions.size());
  Vertex* vx = out.vertices.data() + base;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    vx[v].position = glm::vec3(xf * glm::vec4(mesh.positions[v], 1.0f));
    vx[v].normal = mesh.normals.empty() ? glm::vec3(0) : nxf * mesh.normals[v];
    vx[v].uv = mesh.uvs.empty() ? glm::vec2(0) : mesh.uvs[v];
  }
  if (mesh.normals.empty()) out.has_normals = false;
  const size_t first = out.indices.size(), triangles = mesh.indices.size() / 3;
  out.indices.resize(first + 3 * triangles);
  uint32_t* idx = out.indices.data() + first;
  for (size_t t = 0; t < triangles; ++t) {
    idx[3 * t] = base + mesh.indices[3 * t];
    idx[3 * t + 1] = base + mesh.indices[3 * t + (flip ? 2 : 1)];
    idx[3 * t + 2] = base + mesh.indices[3 * t + (flip ? 1 : 2)];
  }
}

bool import_all(const std::vector<fs::path>& sources, std::vector<SourceModel>& models, Built& b) {
  models.resize(sources.size());
  bool ok = true;
  for (size_t i = 0; i < sources.size(); ++i) {
    const bool imported = import_model(sources[i], models[i], b.diags);
    ok &= imported;
    // Scenery drawn as Blender draws it (source.h). A tree's trunk is not: the ground and its
    // crown close it, and its inside would cost every tree's back faces for nothing.
    if (imported && lower_extension(sources[i]) == ".obj") double_side_open_surfaces(models[i]);
    b.inputs.insert(b.inputs.end(), models[i].inputs.begin(), models[i].inputs.end());
  }
  return ok;
}

pack::Instance place_instance(uint32_t mesh, const glm::mat4& m, const glm::vec3& lo, const glm::vec3& hi) {
  pack::Instance in{};
  in.mesh = mesh;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) in.transform[r * 4 + c] = m[c][r];
  glm::vec3 blo(INFINITY), bhi(-INFINITY);
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 c((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y, (corner & 4) ? hi.z : lo.z);
    const glm::vec3 w = glm::vec3(m * glm::vec4(c, 1.0f));
    blo = glm::min(blo, w);
    bhi = glm::max(bhi, w);
  }
  for (int c = 0; c < 3; ++c) {
    in.bounds.min[c] = blo[c];
    in.bounds.max[c] = bhi[c];
  }
  return in;
}

// The overdraw optimizer pays where overdraw costs. The viewer draws everything depth-first:
// opaque geometry with an empty shader, where a hidden fragment costs a depth test, and cutout
// geometry with a shader that runs the alpha test for every fragment rasterized, nearest
// first or not. So cutout (and blended) geometry is ordered for overdraw, trading up to
// `overdraw_threshold` of vertex cache efficiency; opaque geometry, which runs its vertex
// shader twice (prepass and shading), keeps the cache order the optimizer allows at 1.
ProcessOptions process_options(const CookSettings& st, pack::AlphaMode mode) {
  ProcessOptions o;
  o.overdraw_threshold = mode == pack::AlphaMode::Opaque ? 1.0f : st.overdraw_threshold;
  o.measure_report = st.analyze_overdraw;
  return o;
}

namespace {

// What besides a pack's own inputs decides its bytes: the cooker, the format and the settings.
json settings_json(const CookSettings& st) {
  return {{"cooker", cooker_version()}, {"format", pack::kFormatVersion}, {"compress", st.compress},
          {"textures", st.compress_textures ? kTextureEncoder : "rgba8"}, {"tile", st.static_tile_size},
          {"overdraw", st.overdraw_threshold}};
}

std::string hash_of(const json& j) {
  const std::string text = json_text(j);
  return hex(pack::hash_bytes({reinterpret_cast<const uint8_t*>(text.data()), text.size()}));
}

}  // namespace

std::string settings_key(const CookSettings& st) { return hash_of(settings_json(st)); }

std::string pack_key(pack::PackKind kind, const json& inputs, const CookSettings& st) {
  json k = settings_json(st);
  k["pack"] = pack::pack_kind_name(uint16_t(kind));
  k["desc"] = inputs;
  return hash_of(k);
}

}  // namespace meadow::cook
