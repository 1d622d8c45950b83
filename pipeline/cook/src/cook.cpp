#include "meadow/cook/cook.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <chrono>
#include <cstring>
#include <cmath>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <glm/gtc/quaternion.hpp>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "meadow/cook/file_io.h"
#include "meadow/cook/ground.h"
#include "meadow/cook/scene.h"
#include "meadow/cook/source.h"
#include "meadow/cook/texture.h"
#include "meadow/cook/texture_cache.h"
#include "meadow/pack/reader.h"
#include "meadow/pack/writer.h"
#include "meadow/version.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace meadow::cook {

// The suffix changes with what the cooker makes of the same input (cook4: far forms, world-grid
// tiles that coarsen with distance; cook5: an OBJ's open surfaces double-sided; cook6: triangles
// in a canonical order before optimizing), so caches from before are not trusted.
const char* cooker_version() { return MEADOW_VERSION "+cook6"; }

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string hex(uint64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

// Runs f(0..n-1) on up to `jobs` threads. Results must be written by index so that the
// outcome does not depend on scheduling.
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

uint64_t hash_file(const fs::path& p, bool& exists) {
  std::vector<uint8_t> bytes;
  std::string error;
  exists = read_file(p, bytes, error);
  return exists ? pack::hash_bytes(bytes) : 0;
}

// The box around every mesh of a pack (zero when it has none).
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

// ---- Building one pack ---------------------------------------------------------------------

struct Built {
  PackReport report;
  std::vector<uint8_t> bytes;
  Diagnostics diags;
  std::vector<fs::path> inputs;
  glm::vec3 bounds_lo{0}, bounds_hi{0};  // around its meshes, for framing a model
  bool ok = true;
};

class Stage {
 public:
  Stage(PackReport& r, const char* name) : r_(r), name_(name), t_(Clock::now()) {}
  // A stage run in several steps adds up under its one name.
  ~Stage() {
    const double sec = since(t_);
    for (auto& [name, total] : r_.stage_seconds)
      if (name == name_) {
        total += sec;
        return;
      }
    r_.stage_seconds.emplace_back(name_, sec);
  }

 private:
  PackReport& r_;
  const char* name_;
  Clock::time_point t_;
};

// A texture cache key begun with what every cached texture depends on: what it is, the
// cooker, the pack format, the encoder and its settings.
TextureKey texture_key(const char* what, const EncodeOptions& encode) {
  TextureKey key;
  key.add(what).add(cooker_version()).add(double(pack::kFormatVersion)).add(kTextureEncoder);
  key.add(double(encode.compress)).add(encode.target_psnr_db).add(encode.min_psnr_db);
  return key;
}

// The texture cache folder of a pack, or none when the cache is off.
fs::path texture_cache_of(const CookSettings& st, const std::string& file) {
  return st.texture_cache ? texture_cache_dir(st.out_dir, file) : fs::path();
}

EncodeOptions encode_options(const CookSettings& st) {
  EncodeOptions o;
  o.compress = st.compress_textures;
  return o;
}

// The report's texture figures, and a note for each texture the quality floor kept RGBA8.
void report_textures(PackReport& report, const std::vector<CookedTexture>& textures) {
  report.textures = uint32_t(textures.size());
  for (const CookedTexture& t : textures) {
    report.texture_bytes += t.bytes();
    TextureReport r;
    r.name = t.name;
    r.format = pack::texture_format_name(t.format);
    r.bytes = t.bytes();
    r.rgba8_bytes = t.quality.rgba8_bytes;
    r.psnr_db = t.format == uint8_t(pack::TextureFormat::RGBA8) ? std::numeric_limits<double>::infinity() : t.quality.psnr_db;
    r.encode_ms = t.quality.encode_ms;
    if (t.format != uint8_t(pack::TextureFormat::RGBA8)) r.fit = t.quality.fit;
    r.max_coverage_error = t.quality.max_coverage_error;
    r.cutout = t.flags & pack::kTextureCutoutCoverage;
    r.kept_rgba8 = t.quality.kept_rgba8;
    r.cached = t.cached;
    if (!r.kept_rgba8.empty()) report.notes.push_back("texture '" + t.name + "' kept RGBA8: " + r.kept_rgba8);
    report.texture_details.push_back(std::move(r));
  }
}

// Materials and their textures for one pack.
class MaterialTable {
 public:
  MaterialTable(Built& b, const CookSettings& st)
      : b_(b), jobs_(st.jobs), encode_(encode_options(st)), cache_(texture_cache_of(st, b.report.file), !st.force) {}

  uint32_t add(const SourceMaterial& m) {
    materials_.push_back(m);
    return uint32_t(materials_.size() - 1);
  }

  // Decodes and cooks every texture and decides cutout; after this, alpha_mode() is final.
  void cook() {
    tex_jobs_.clear();
    for (size_t i = 0; i < materials_.size(); ++i) {
      if (materials_[i].base_color_texture || materials_[i].alpha_texture) tex_jobs_.push_back({i, 0});
      if (materials_[i].normal_texture) tex_jobs_.push_back({i, 1});
    }
    cooked_tex_.assign(tex_jobs_.size(), {});
    tex_diags_.assign(tex_jobs_.size(), {});
    tex_status_.assign(tex_jobs_.size(), 0);
    tex_inferred_.assign(tex_jobs_.size(), 0);
    parallel_for(tex_jobs_.size(), jobs_, [&](size_t k) {
      // Each image is read once: the bytes that are hashed for the cache are the bytes decoded.
      const SourceMaterial& m = materials_[tex_jobs_[k].material];
      Images images{read_image(m.base_color_texture), read_image(m.alpha_texture), read_image(m.normal_texture)};
      TextureKey key = texture_key("material texture", encode_);
      const bool keyed = cache_.enabled() && key_of(tex_jobs_[k], images, key);
      CachedTexture hit;
      if (keyed && cache_.find(key.value(), hit)) {
        cooked_tex_[k] = std::move(hit.texture);
        cooked_tex_[k].cached = true;
        tex_inferred_[k] = hit.inferred_cutout;
        for (const Diagnostic& d : hit.warnings) tex_diags_[k].warn(d.file, d.line, d.message);
        tex_status_[k] = 1;
        return;
      }
      cook_one(k, images);
      if (keyed && tex_status_[k]) cache_.store(key.value(), cooked_tex_[k], tex_inferred_[k], tex_diags_[k].items());
    });
    textures_cooked_ = true;
  }

  // A material's alpha mode, cutout inferred from its texture included (after cook()).
  pack::AlphaMode alpha_mode(uint32_t material) const {
    for (size_t k = 0; k < tex_jobs_.size(); ++k)
      if (tex_jobs_[k].material == material && tex_jobs_[k].role == 0 && tex_inferred_[k]) return pack::AlphaMode::Cutout;
    return materials_[material].alpha_mode;
  }

  // Writes Materials and Textures (cooking the textures first if cook() was not called).
  void write(pack::PackBuilder& pack) {
    if (!textures_cooked_) cook();
    cache_.prune();
    write_rows(pack);
  }

 private:
  struct Job {
    size_t material;
    int role;  // 0 base colour (+ alpha mask), 1 normal
  };

  // A job's images, their bytes read (see read_image).
  struct Images {
    TextureRef base, alpha, normal;
  };

  // The name the cooked texture carries in the pack.
  static std::string texture_name(const SourceMaterial& m, int role) {
    if (role == 1) return m.name + ".normal";
    return !m.base_color_texture.path.empty() ? m.base_color_texture.path.filename().string()
           : !m.alpha_texture.path.empty()   ? m.alpha_texture.path.filename().string()
                                             : m.name + ".base";
  }

  // Adds to `key` (begun by texture_key) the rest of what decides job's cooked texture: the
  // bytes of its images, the names it and its messages carry, the material's alpha settings; false when
  // an image cannot be read (that texture is cooked, or falls back, every time).
  bool key_of(const Job& job, const Images& images, TextureKey& key) const {
    const SourceMaterial& m = materials_[job.material];
    key.add(texture_name(m, job.role)).add(double(job.role));
    if (job.role == 1) return key.add_image(images.normal);
    key.add(double(m.alpha_mode)).add(double(m.alpha_cutoff));
    key.add(double(bool(images.base))).add(double(bool(images.alpha)));
    return (!images.base || key.add_image(images.base)) && (!images.alpha || key.add_image(images.alpha));
  }

  // Decodes, filters and encodes job k's texture (tex_status_[k] 1 on success).
  void cook_one(size_t k, const Images& images) {
    const SourceMaterial& m = materials_[tex_jobs_[k].material];
    std::vector<uint8_t> rgba;
    uint32_t w = 0, h = 0;
    int channels = 0;
    if (tex_jobs_[k].role == 1) {
      if (images.normal.missing || !decode_image(images.normal, rgba, w, h, channels, tex_diags_[k])) return;
      cooked_tex_[k] = cook_texture(texture_name(m, 1), std::move(rgba), w, h, TextureUsage::Normal, {});
      encode_texture(cooked_tex_[k], encode_);
      tex_status_[k] = 1;
      return;
    }
    bool have_base = images.base && !images.base.missing && decode_image(images.base, rgba, w, h, channels, tex_diags_[k]);
    if (images.base && !have_base) return;  // missing: checker
    // map_d: the mask's luminance (or alpha) becomes the base texture's alpha.
    if (images.alpha) {
      std::vector<uint8_t> mask;
      uint32_t mw = 0, mh = 0;
      int mc = 0;
      if (images.alpha.missing || !decode_image(images.alpha, mask, mw, mh, mc, tex_diags_[k])) {
        if (!have_base) return;
      } else {
        if (!have_base) {
          rgba.assign(size_t(mw) * mh * 4, 255);
          w = mw;
          h = mh;
        }
        for (uint32_t y = 0; y < h; ++y)
          for (uint32_t x = 0; x < w; ++x) {
            const uint8_t* p = &mask[((size_t(y) * mh / h) * mw + size_t(x) * mw / w) * 4];
            rgba[(size_t(y) * w + x) * 4 + 3] = (mc == 2 || mc == 4) ? p[3] : uint8_t((p[0] + p[1] + p[2]) / 3);
          }
      }
    }
    TextureOptions opt;
    bool cutout = m.alpha_mode == pack::AlphaMode::Cutout;
    if (!cutout && m.alpha_mode == pack::AlphaMode::Opaque && (channels == 2 || channels == 4)) {
      // Texture alpha on an opaque material: alpha-cut foliage exported without a flag.
      size_t holes = 0;
      for (size_t i = 3; i < rgba.size(); i += 4) holes += rgba[i] < 128;
      if (holes * 100 > rgba.size() / 4) {
        cutout = true;
        tex_inferred_[k] = true;
      }
    }
    opt.cutout = cutout;
    opt.cutoff = m.alpha_cutoff;
    cooked_tex_[k] = cook_texture(texture_name(m, 0), std::move(rgba), w, h, TextureUsage::Color, opt);
    encode_texture(cooked_tex_[k], encode_);
    tex_status_[k] = 1;
  }

  void write_rows(pack::PackBuilder& pack) {
    std::vector<CookedTexture> textures;
    int checker = -1;
    std::vector<pack::Material> rows(materials_.size());
    for (size_t i = 0; i < materials_.size(); ++i) {
      const SourceMaterial& m = materials_[i];
      pack::Material& row = rows[i];
      row.name = pack.add_string(m.name);
      row.base_color_texture = row.normal_texture = row.specular_texture = pack::kNone;
      for (int c = 0; c < 4; ++c) row.base_color[c] = m.base_color[c];
      for (int c = 0; c < 3; ++c) row.emissive[c] = m.emissive[c];
      row.specular_strength = m.specular;
      row.shininess = m.shininess;
      row.alpha_cutoff = std::clamp(m.alpha_cutoff, 0.0f, 1.0f);
      row.alpha_mode = uint8_t(m.alpha_mode);
      row.flags = m.double_sided ? pack::kMaterialDoubleSided : 0;
    }
    for (size_t k = 0; k < tex_jobs_.size(); ++k) {
      b_.diags.append(tex_diags_[k]);
      pack::Material& row = rows[tex_jobs_[k].material];
      uint32_t index;
      if (tex_status_[k]) {
        index = uint32_t(textures.size());
        textures.push_back(std::move(cooked_tex_[k]));
      } else {
        if (checker < 0) {
          checker = int(textures.size());
          textures.push_back(checker_texture());
          encode_texture(textures.back(), encode_);
        }
        index = uint32_t(checker);
        row.flags |= pack::kMaterialMissingTexture;
      }
      if (tex_jobs_[k].role == 1) {
        if (tex_status_[k]) row.normal_texture = index;  // no fallback for normals: flat is fine
      } else {
        row.base_color_texture = index;
        if (tex_inferred_[k]) {
          row.alpha_mode = uint8_t(pack::AlphaMode::Cutout);
          row.flags |= pack::kMaterialCutoutInferred | pack::kMaterialDoubleSided;
          b_.report.notes.push_back("material '" + materials_[tex_jobs_[k].material].name +
                                    "': cutout inferred from texture alpha");
        } else if (materials_[tex_jobs_[k].material].alpha_texture) {
          b_.report.notes.push_back("material '" + materials_[tex_jobs_[k].material].name + "': cutout from map_d");
        }
      }
    }
    for (size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].alpha_mode == uint8_t(pack::AlphaMode::Cutout)) {
        rows[i].flags |= pack::kMaterialDoubleSided;  // cards and leaves: always
      } else if (materials_[i].double_sided_inferred) {
        std::string note = "material '";
        note.append(materials_[i].name).append("': drawn double-sided (an open surface uses it)");
        b_.report.notes.push_back(std::move(note));
      }
    }
    pack.add_table<pack::Material>(rows);
    if (!textures.empty()) write_textures(pack, textures);
    report_textures(b_.report, textures);
  }

  std::vector<Job> tex_jobs_;
  std::vector<CookedTexture> cooked_tex_;
  std::vector<Diagnostics> tex_diags_;
  std::vector<int> tex_status_;  // 1 ok, 0 fallback
  std::vector<uint8_t> tex_inferred_;  // not vector<bool>: jobs write neighbouring entries at once
  bool textures_cooked_ = false;
  Built& b_;
  unsigned jobs_;
  EncodeOptions encode_;
  TextureCache cache_;
  std::vector<SourceMaterial> materials_;
};

// World-space triangles of one node, appended to `out` with `material` remapped.
void append_node(const SourceModel& m, const SourceNode& node, const glm::mat4& extra, Triangles& out) {
  const SourceMesh& mesh = m.meshes[node.mesh];
  const glm::mat4 xf = extra * node.transform;
  const glm::mat3 nxf = glm::transpose(glm::inverse(glm::mat3(xf)));
  const bool flip = glm::determinant(glm::mat3(xf)) < 0;
  const uint32_t base = uint32_t(out.vertices.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    Vertex vx;
    vx.position = glm::vec3(xf * glm::vec4(mesh.positions[v], 1.0f));
    vx.normal = mesh.normals.empty() ? glm::vec3(0) : nxf * mesh.normals[v];
    vx.uv = mesh.uvs.empty() ? glm::vec2(0) : mesh.uvs[v];
    out.vertices.push_back(vx);
  }
  if (mesh.normals.empty()) out.has_normals = false;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    out.indices.push_back(base + mesh.indices[t]);
    out.indices.push_back(base + mesh.indices[t + (flip ? 2 : 1)]);
    out.indices.push_back(base + mesh.indices[t + (flip ? 1 : 2)]);
  }
}

// Imports every source; materials are merged by name across files.
bool import_all(const std::vector<fs::path>& sources, std::vector<SourceModel>& models, Built& b) {
  models.resize(sources.size());
  bool ok = true;
  for (size_t i = 0; i < sources.size(); ++i) {
    const bool imported = import_model(sources[i], models[i], b.diags);
    ok &= imported;
    // Scenery drawn as Blender draws it (source.h). A tree's trunk is not: the ground and its
    // crown close it, and its inside would cost every tree's back faces for nothing.
    std::string ext = sources[i].extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (imported && ext == ".obj") double_side_open_surfaces(models[i]);
    b.inputs.insert(b.inputs.end(), models[i].inputs.begin(), models[i].inputs.end());
  }
  return ok;
}

// Static-like geometry. A mesh placed by one node is baked into world space and merged per
// material, split into square tiles on the ground plane so the viewer can cull them. A mesh
// placed by several nodes stays one mesh in its own space, with an instance per node.
// An instance of `mesh` placed by `m`, with the world bounds of its local box [lo, hi].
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
  o.measure_overdraw = st.analyze_overdraw;
  return o;
}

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

void build_merged(const std::vector<SourceModel>& models, float tile, const CookSettings& st,
                  pack::PackBuilder& pack, Built& b) {
  const bool compress = st.compress;
  const unsigned jobs = st.jobs;
  MaterialTable materials(b, st);
  std::map<std::string, uint32_t> material_index;
  std::map<std::pair<TileKey, uint32_t>, Triangles> buckets;  // (tile, material)
  struct Shared {
    const SourceModel* model;
    uint32_t mesh, material;
    std::vector<const SourceNode*> nodes;
  };
  std::vector<Shared> shared;
  float max_step = 0.001f;  // metres
  // Tiled scenes store positions on a world grid: the largest power of two metres within
  // max_step near the centre, and twice as coarse at each tile level further out (the step
  // stays a fixed fraction of the tile, and of the distance it is seen from).
  const bool tiled = tile > 0 && tile < 1e30f;
  const float base_step = std::exp2(std::floor(std::log2(max_step)));
  auto level_step = [&](int level) { return std::ldexp(base_step, level); };
  // The coarsest step a batch of a tile at this level is stored with (a model: its own step).
  auto batch_step = [&](int level) { return tiled ? level_step(level) : max_step; };
  {
    Stage s(b.report, "merge");
    if (tile <= 0) {
      // Automatic (a single model).
      glm::vec3 lo(INFINITY), hi(-INFINITY);
      for (const SourceModel& m : models)
        for (const SourceNode& node : m.nodes)
          for (const glm::vec3& p : m.meshes[node.mesh].positions) {
            glm::vec3 w = glm::vec3(node.transform * glm::vec4(p, 1.0f));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
          }
      // A model is viewed whole: one tile, so no mesh is cut at tile borders.
      tile = std::numeric_limits<float>::max();
      // Units are unknown: positions keep 1/16384 of the model's size, as gltfpack's default.
      max_step = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-6f}) / 16383.0f;
    }
    for (const SourceModel& m : models) {
      std::vector<uint32_t> remap(m.materials.size());
      for (size_t i = 0; i < m.materials.size(); ++i) {
        auto [it, fresh] = material_index.emplace(m.materials[i].name, 0);
        if (fresh) it->second = materials.add(m.materials[i]);
        remap[i] = it->second;
      }
      std::vector<std::vector<const SourceNode*>> users(m.meshes.size());
      for (const SourceNode& node : m.nodes) users[node.mesh].push_back(&node);
      for (uint32_t mi = 0; mi < m.meshes.size(); ++mi)
        if (users[mi].size() >= 2) shared.push_back({&m, mi, remap[m.meshes[mi].material], users[mi]});
      for (const SourceNode& node : m.nodes) {
        if (users[node.mesh].size() >= 2) continue;
        Triangles tri;
        append_node(m, node, glm::mat4(1.0f), tri);
        // Tiles store positions on the world's grid of their level (see level_step): each
        // vertex goes onto the grid one level coarser than its own place, so that it is exactly
        // representable in every tile that may hold a triangle of it, and tiles meet seamlessly.
        if (tiled)
          for (Vertex& v : tri.vertices) {
            const float grid = level_step(tile_of(v.position, tile).level + 1);
            v.position = glm::round(v.position / grid) * grid;
          }
        const uint32_t mat = remap[m.meshes[node.mesh].material];
        // Each triangle goes to the tile of its centre. One tile (a model, the balloon) must not
        // be cut at the origin by floor(-x / huge) == -1.
        std::vector<TileKey> tiles(tri.indices.size() / 3);
        bool one_tile = true;
        for (size_t t = 0; t + 2 < tri.indices.size(); t += 3) {
          glm::vec3 c = (tri.vertices[tri.indices[t]].position + tri.vertices[tri.indices[t + 1]].position +
                         tri.vertices[tri.indices[t + 2]].position) / 3.0f;
          tiles[t / 3] = tiled ? tile_of(c, tile) : TileKey{0, 0, 0};
          one_tile = one_tile && tiles[t / 3] == tiles[0];
        }
        if (tiles.empty()) continue;
        if (one_tile) {
          // The whole node in one tile: its indexed vertices go in as they are.
          Triangles& dst = buckets[{tiles[0], mat}];
          if (!tri.has_normals) dst.has_normals = false;
          const uint32_t base = uint32_t(dst.vertices.size());
          dst.vertices.insert(dst.vertices.end(), tri.vertices.begin(), tri.vertices.end());
          for (size_t t = 0; t + 2 < tri.indices.size(); t += 3)
            for (int k = 0; k < 3; ++k) dst.indices.push_back(base + tri.indices[t + k]);
          continue;
        }
        for (size_t t = 0; t + 2 < tri.indices.size(); t += 3) {
          Triangles& dst = buckets[{tiles[t / 3], mat}];
          if (!tri.has_normals) dst.has_normals = false;
          for (int k = 0; k < 3; ++k) {
            dst.indices.push_back(uint32_t(dst.vertices.size()));
            dst.vertices.push_back(tri.vertices[tri.indices[t + k]]);
          }
        }
      }
    }
  }
  {
    // Textures before geometry: cutout inferred from a texture's alpha decides how that
    // material's triangles are ordered.
    Stage s(b.report, "textures");
    materials.cook();
  }
  auto popt = [&](uint32_t material, int level) {
    ProcessOptions o = process_options(st, materials.alpha_mode(material));
    o.position_step = batch_step(level);
    o.world_grid = tiled;
    return o;
  };
  std::vector<std::pair<TileKey, uint32_t>> keys;
  for (auto& [k, v] : buckets) keys.push_back(k);
  std::vector<std::vector<ProcessedMesh>> processed(keys.size() + shared.size());
  {
    Stage s(b.report, "optimize");
    parallel_for(processed.size(), jobs, [&](size_t i) {
      if (i < keys.size()) {
        processed[i] = split_mesh(process_mesh(std::move(buckets[keys[i]]), popt(keys[i].second, keys[i].first.level)));
      } else {
        const Shared& sh = shared[i - keys.size()];
        SourceNode local;
        local.mesh = sh.mesh;
        Triangles tri;
        append_node(*sh.model, local, glm::mat4(1.0f), tri);
        processed[i] = split_mesh(process_mesh(std::move(tri), popt(sh.material, 0)));
      }
    });
  }
  std::vector<BatchGroup> groups;
  std::vector<std::string> mesh_names;
  std::map<TileKey, uint32_t> tile_mesh;
  auto add_groups = [&](std::vector<ProcessedMesh>& pieces, uint32_t mesh, uint32_t mat, int level) {
    for (ProcessedMesh& pm : pieces) {
      if (pm.indices.empty()) continue;
      b.report.mesh.accumulate(pm.stats);
      BatchGroup g;
      g.mesh = mesh;
      g.material = mat;
      g.position_step = batch_step(level);
      g.world_grid = tiled;
      g.vertices = std::move(pm.vertices);
      g.lods.push_back(Lod{std::move(pm.indices), 0.0f, false});
      groups.push_back(std::move(g));
    }
  };
  for (size_t i = 0; i < keys.size(); ++i) {
    const auto& [key, mat] = keys[i];
    if (processed[i].empty() || processed[i][0].indices.empty()) continue;  // all degenerate
    auto [it, fresh] = tile_mesh.emplace(key, uint32_t(mesh_names.size()));
    if (fresh) mesh_names.push_back(tile_name(key));
    add_groups(processed[i], it->second, mat, key.level);
  }
  std::vector<pack::Instance> instances;
  for (size_t k = 0; k < shared.size(); ++k) {
    std::vector<ProcessedMesh>& pieces = processed[keys.size() + k];
    if (pieces.empty() || pieces[0].indices.empty()) continue;
    const Shared& sh = shared[k];
    const uint32_t mesh = uint32_t(mesh_names.size());
    const std::string& name = sh.model->meshes[sh.mesh].name;
    mesh_names.push_back(name.empty() ? "mesh" + std::to_string(mesh) : name);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const ProcessedMesh& pm : pieces)
      for (const Vertex& v : pm.vertices) {
        lo = glm::min(lo, v.position);
        hi = glm::max(hi, v.position);
      }
    for (const SourceNode* node : sh.nodes) instances.push_back(place_instance(mesh, node->transform, lo, hi));
    add_groups(pieces, mesh, sh.material, 0);
  }
  // Counted here, over every piece: pieces left empty are not added as groups.
  b.report.mesh.dropped_triangles = 0;
  for (const auto& pieces : processed)
    if (!pieces.empty()) b.report.mesh.dropped_triangles += pieces[0].stats.dropped_triangles;
  const std::string label = models.size() == 1 ? models[0].path.string() : b.report.file;
  if (b.report.mesh.dropped_triangles)
    b.diags.warn(label, 0, std::to_string(b.report.mesh.dropped_triangles) +
                                       " triangles with non-finite positions were dropped");
  if (groups.empty()) {
    b.diags.error(label, 0, "no drawable triangles are left (all were degenerate or non-finite)");
    b.ok = false;
    return;
  }
  {
    Stage s(b.report, "encode");
    b.report.geometry = write_geometry(pack, std::move(groups), mesh_names, compress, max_step);
    if (!instances.empty()) pack.add_table<pack::Instance>(instances);
    b.report.instances = instances.size();
    // Triangles drawn, counting every placement, for comparison with the source.
  }
  Stage s(b.report, "textures");
  materials.write(pack);
}

void finish(pack::PackBuilder& pack, Built& b) {
  Stage s(b.report, "validate");
  b.bytes = pack.serialize();
  // The writer computed every checksum a moment ago: the self-check is of structure,
  // references and payloads, without copying the pack or hashing it again.
  pack::ReadOptions options;
  options.verify_checksums = false;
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
Built build_static(const std::vector<fs::path>& sources, const CookSettings& st, pack::PackKind kind,
                   const std::string& file, float tile, const SceneDesc* scene = nullptr) {
  Built b;
  b.report.file = file;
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
  finish(pack, b);
  return b;
}

float wind_phase_of(glm::vec3 p) {
  // Deterministic, spatially uncorrelated phase: neighbouring trees do not sway in step.
  uint32_t h = uint32_t(int32_t(std::floor(p.x * 10))) * 73856093u ^ uint32_t(int32_t(std::floor(p.z * 10))) * 19349663u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return float(h % 10000) / 10000.0f * 6.2831853f;
}

Built build_trees(const SceneDesc& scene, const CookSettings& st) {
  Built b;
  b.report.file = "trees.mpk";
  pack::PackBuilder pack(pack::PackKind::Trees);
  MaterialTable materials(b, st);
  std::map<std::string, uint32_t> material_index;
  std::vector<BatchGroup> groups;
  std::vector<std::string> names;
  std::vector<std::vector<ProcessedMesh>> per_proto(scene.prototypes.size());
  std::vector<std::vector<uint32_t>> proto_materials(scene.prototypes.size());
  std::vector<std::vector<Triangles>> proto_triangles(scene.prototypes.size());  // per material
  std::vector<std::vector<bool>> proto_far(scene.prototypes.size());  // per material: the far form's
  {
    Stage s(b.report, "import");
    std::map<fs::path, SourceModel> cache;
    for (size_t p = 0; p < scene.prototypes.size(); ++p) {
      const TreePrototypeDesc& proto = scene.prototypes[p];
      auto it = cache.find(proto.source);
      if (it == cache.end()) {
        SourceModel m;
        if (!import_model(proto.source, m, b.diags)) {
          b.ok = false;
          return b;
        }
        b.inputs.insert(b.inputs.end(), m.inputs.begin(), m.inputs.end());
        it = cache.emplace(proto.source, std::move(m)).first;
      }
      const SourceModel& m = it->second;
      // (far form?, material) -> triangles: the far form's are kept apart, even in a material
      // the tree itself uses, since they become another LOD.
      std::map<std::pair<bool, uint32_t>, Triangles> by_material;
      std::set<std::string> found;
      auto listed = [](const std::vector<std::string>& list, const std::string& o) {
        return std::find(list.begin(), list.end(), o) != list.end();
      };
      for (const SourceNode& node : m.nodes) {
        const std::string& obj = node.name.empty() ? m.meshes[node.mesh].name : node.name;
        const bool far = listed(proto.far_objects, obj);
        if (!far && !proto.objects.empty() && !listed(proto.objects, obj)) continue;
        found.insert(obj);
        const SourceMaterial& sm = m.materials[m.meshes[node.mesh].material];
        auto [mi, fresh] = material_index.emplace(proto.source.string() + "|" + sm.name, 0);
        if (fresh) mi->second = materials.add(sm);
        append_node(m, node, glm::mat4(1.0f), by_material[{far, mi->second}]);
      }
      for (const auto* wanted : {&proto.objects, &proto.far_objects})
        for (const std::string& o : *wanted)
          if (!found.count(o))
            b.diags.error(scene.file.string(), 0,
                          "tree prototype '" + proto.name + "': object '" + o + "' is not in " + proto.source.string());
      if (by_material.empty() || by_material.begin()->first.first) {
        b.diags.error(scene.file.string(), 0, "tree prototype '" + proto.name + "' has no triangles" +
                                                  (by_material.empty() ? "" : " but its far form's"));
        b.ok = false;
        continue;
      }
      for (auto& [key, tri] : by_material) {
        proto_triangles[p].push_back(std::move(tri));
        proto_materials[p].push_back(key.second);
        proto_far[p].push_back(key.first);
      }
    }
    if (b.diags.has_errors()) b.ok = false;
    if (!b.ok) return b;
  }
  {
    Stage s(b.report, "textures");  // before geometry: see process_options
    materials.cook();
  }
  {
    Stage s(b.report, "optimize");
    for (size_t p = 0; p < scene.prototypes.size(); ++p)
      for (size_t k = 0; k < proto_triangles[p].size(); ++k)
        per_proto[p].push_back(
            process_mesh(std::move(proto_triangles[p][k]), process_options(st, materials.alpha_mode(proto_materials[p][k]))));
  }
  {
    Stage s(b.report, "lod");
    // Tree prototypes are small; each must fit 16-bit indices with its LODs sharing vertices.
    // Three LODs: the tree, half its triangles, and then its far form where it has one (a
    // crossed pair costs a few triangles and a little fill, where the tree's simplified card
    // soup still costs layers of alpha-tested overdraw), else a fifth of its triangles.
    std::vector<std::vector<BatchGroup>> out(scene.prototypes.size());
    parallel_for(scene.prototypes.size(), st.jobs, [&](size_t p) {
      const bool has_far = std::find(proto_far[p].begin(), proto_far[p].end(), true) != proto_far[p].end();
      for (size_t k = 0; k < per_proto[p].size(); ++k) {
        ProcessedMesh& pm = per_proto[p][k];
        BatchGroup g;
        g.mesh = uint32_t(p);
        g.material = proto_materials[p][k];
        if (proto_far[p][k]) {
          g.lods.resize(2);  // nothing at LODs 0 and 1
          g.lods.push_back(Lod{pm.indices, 0.0f, false});
        } else {
          Lod l1 = simplify_lod(pm, 0.5f, 0.02f);
          g.lods.push_back(Lod{pm.indices, 0.0f, false});
          g.lods.push_back(std::move(l1));
          if (!has_far) g.lods.push_back(simplify_lod(pm, 0.2f, 0.08f));
        }
        g.vertices = pm.vertices;
        out[p].push_back(std::move(g));
      }
    });
    for (size_t p = 0; p < scene.prototypes.size(); ++p) {
      names.push_back(scene.prototypes[p].name);
      std::vector<LodReport> lr(3);
      for (size_t k = 0; k < out[p].size(); ++k) {
        b.report.mesh.accumulate(per_proto[p][k].stats);
        for (uint32_t l = 0; l < out[p][k].lods.size(); ++l) {
          lr[l].lod = l;
          lr[l].triangles += out[p][k].lods[l].indices.size() / 3;
          lr[l].error = std::max(lr[l].error, out[p][k].lods[l].error);
          lr[l].sloppy |= out[p][k].lods[l].sloppy;
          lr[l].far_form |= proto_far[p][k] && !out[p][k].lods[l].indices.empty();
        }
        groups.push_back(std::move(out[p][k]));
      }
      b.report.lods[scene.prototypes[p].name] = lr;
    }
  }
  {
    Stage s(b.report, "encode");
    b.report.geometry = write_geometry(pack, std::move(groups), names, st.compress);
  }
  {
    Stage s(b.report, "instances");
    // World bounds of each instance: the prototype's box, transformed.
    std::vector<glm::vec3> lo(scene.prototypes.size(), glm::vec3(INFINITY)), hi(scene.prototypes.size(), glm::vec3(-INFINITY));
    for (size_t p = 0; p < per_proto.size(); ++p)
      for (const ProcessedMesh& pm : per_proto[p])
        for (const Vertex& v : pm.vertices) {
          lo[p] = glm::min(lo[p], v.position);
          hi[p] = glm::max(hi[p], v.position);
        }
    std::vector<pack::Instance> rows;
    for (const TreeInstanceDesc& t : scene.trees) {
      const glm::mat4 m = glm::translate(glm::mat4(1.0f), t.position) * glm::mat4_cast(t.rotation) *
                          glm::scale(glm::mat4(1.0f), t.scale);
      pack::Instance in = place_instance(t.prototype, m, lo[t.prototype], hi[t.prototype]);
      in.params[0] = t.wind_phase ? *t.wind_phase : wind_phase_of(t.position);
      in.params[1] = scene.wind_strength;
      rows.push_back(in);
    }
    pack.add_table<pack::Instance>(rows);
    b.report.instances = rows.size();
  }
  {
    Stage s(b.report, "textures");
    materials.write(pack);
  }
  finish(pack, b);
  return b;
}

Built build_balloon(const SceneDesc& scene, const CookSettings& st) {
  Built b;
  b.report.file = "balloon.mpk";
  std::vector<SourceModel> models;
  {
    Stage s(b.report, "import");
    if (!import_all(scene.balloon_sources, models, b)) {
      b.ok = false;
      return b;
    }
  }
  pack::PackBuilder pack(pack::PackKind::Balloon);
  // One tile for the whole balloon: it moves as one.
  build_merged(models, std::numeric_limits<float>::max(), st, pack, b);
  std::vector<pack::PathSample> samples;
  for (const PathSampleDesc& d : scene.balloon_path) {
    pack::PathSample s{};
    for (int c = 0; c < 3; ++c) s.position[c] = d.position[c];
    s.rotation[0] = d.rotation.x;
    s.rotation[1] = d.rotation.y;
    s.rotation[2] = d.rotation.z;
    s.rotation[3] = d.rotation.w;
    samples.push_back(s);
  }
  pack::AnimationPath path{pack.add_string("balloon"), 0, uint32_t(samples.size()), scene.balloon_sample_rate,
                           scene.balloon_loops ? pack::kPathLoops : 0u, 0, {0, 0}};
  pack.add_row(path);
  pack.add_table<pack::PathSample>(samples);
  b.report.path_samples = samples.size();
  finish(pack, b);
  return b;
}

// ---- Scene pack ----------------------------------------------------------------------------

glm::vec3 catmull_rom(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2, const glm::vec3& p3, float t) {
  const float t2 = t * t, t3 = t2 * t;
  return 0.5f * ((2.0f * p1) + (-p0 + p2) * t + (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3) * t2 +
                 (-p0 + 3.0f * p1 - 3.0f * p2 + p3) * t3);
}

}  // namespace

// Smooth path through the waypoints (Catmull-Rom), resampled at equal arc length so the
// camera moves at a constant speed.
std::vector<pack::TourSample> bake_tour(const std::vector<WaypointDesc>& wps, float speed, float spacing) {
  std::vector<pack::TourSample> out;
  if (wps.size() < 2) return out;
  struct Dense {
    glm::vec3 p, t;
    float s;
  };
  std::vector<Dense> dense;
  const int steps = 64;
  const size_t n = wps.size();
  auto at = [&](long i) { return wps[size_t(std::clamp<long>(i, 0, long(n) - 1))]; };
  float s = 0;
  for (size_t seg = 0; seg + 1 < n; ++seg) {
    for (int k = (seg == 0 ? 0 : 1); k <= steps; ++k) {
      const float t = float(k) / steps;
      const long i = long(seg);
      glm::vec3 p = catmull_rom(at(i - 1).position, at(i).position, at(i + 1).position, at(i + 2).position, t);
      glm::vec3 tg = catmull_rom(at(i - 1).target, at(i).target, at(i + 1).target, at(i + 2).target, t);
      if (!dense.empty()) s += glm::length(p - dense.back().p);
      dense.push_back({p, tg, s});
    }
  }
  const float total = s;
  size_t j = 0;
  for (float d = 0;; d += spacing) {
    d = std::min(d, total);
    while (j + 1 < dense.size() && dense[j + 1].s < d) ++j;
    const Dense& a = dense[j];
    const Dense& b = dense[std::min(j + 1, dense.size() - 1)];
    const float f = b.s > a.s ? (d - a.s) / (b.s - a.s) : 0.0f;
    pack::TourSample ts{};
    const glm::vec3 p = glm::mix(a.p, b.p, f), tg = glm::mix(a.t, b.t, f);
    for (int c = 0; c < 3; ++c) {
      ts.position[c] = p[c];
      ts.target[c] = tg[c];
    }
    ts.arc_length = d;
    ts.time = d / speed;
    out.push_back(ts);
    if (d >= total) break;
  }
  return out;
}

namespace {

Built build_scene_pack(const SceneDesc& scene, const std::vector<PackReport>& others, const CookSettings& st) {
  Built b;
  b.report.file = "scene.mpk";
  pack::PackBuilder pack(pack::PackKind::Scene);
  {
    Stage s(b.report, "lights");
    std::vector<pack::Light> lights;
    for (const LightDesc& d : scene.lights) {
      pack::Light l{};
      l.name = pack.add_string(d.name);
      l.type = uint8_t(d.type);
      l.flags = d.night_only ? pack::kLightNightOnly : 0;
      for (int c = 0; c < 3; ++c) {
        l.color[c] = d.color[c];
        l.position[c] = d.position[c];
      }
      const glm::vec3 dir = glm::length(d.direction) > 0 ? glm::normalize(d.direction) : glm::vec3(0, -1, 0);
      for (int c = 0; c < 3; ++c) l.direction[c] = dir[c];
      l.intensity = d.intensity;
      l.range = d.range;
      l.inner_cone = std::cos(glm::radians(d.inner_cone_deg));
      l.outer_cone = std::cos(glm::radians(d.outer_cone_deg));
      lights.push_back(l);
    }
    if (!lights.empty()) pack.add_table<pack::Light>(lights);
    b.report.lights = lights.size();
  }
  {
    Stage s(b.report, "tour");
    // Half-metre spacing, coarser for very long tours (a model in millimetres).
    float length = 0;
    for (size_t i = 1; i < scene.tour.size(); ++i) length += glm::length(scene.tour[i].position - scene.tour[i - 1].position);
    auto tour = bake_tour(scene.tour, scene.tour_speed, std::max(0.5f, length / 2000.0f));
    if (!tour.empty()) pack.add_table<pack::TourSample>(tour);
    b.report.tour_samples = tour.size();
  }
  std::vector<CookedTexture> textures;
  pack::Sky sky{};
  sky.day_cubemap = sky.night_cubemap = pack::kNone;
  {
    Stage s(b.report, "sky");
    TextureCache cache(texture_cache_of(st, b.report.file), !st.force);
    const EncodeOptions encode = encode_options(st);
    // The day and night cubemaps side by side (two jobs): encoding is most of the sky's cost.
    struct Cube {
      const char* name;
      std::array<TextureRef, 6> refs;
      CookedTexture texture;
      Diagnostics diags;
      bool ok = false;
    };
    std::vector<Cube> cubes;
    for (int which = 0; which < 2; ++which) {
      const auto& faces = which == 0 ? scene.sky_day : scene.sky_night;
      if (!faces) continue;
      Cube& c = cubes.emplace_back();
      c.name = which == 0 ? "sky_day" : "sky_night";
      for (int f = 0; f < 6; ++f) {
        c.refs[f].path = (*faces)[f];
        c.refs[f].named_in = scene.file.string();
        b.inputs.push_back((*faces)[f]);
      }
    }
    constexpr uint32_t kSkySize = 1024;
    parallel_for(cubes.size(), st.jobs, [&](size_t i) {
      Cube& c = cubes[i];
      for (TextureRef& r : c.refs) r = read_image(r);  // hashed and decoded from the same bytes
      TextureKey key = texture_key("cubemap", encode);
      key.add(c.name).add(double(kSkySize));
      bool keyed = cache.enabled();
      for (const TextureRef& r : c.refs) keyed = keyed && key.add_image(r);
      CachedTexture hit;
      if (keyed && cache.find(key.value(), hit)) {
        c.texture = std::move(hit.texture);
        c.texture.cached = true;
        for (const Diagnostic& d : hit.warnings) c.diags.warn(d.file, d.line, d.message);
        c.ok = true;
        return;
      }
      c.ok = cook_cubemap(c.name, c.refs, kSkySize, c.texture, c.diags);
      if (!c.ok) return;
      encode_texture(c.texture, encode);
      if (keyed) cache.store(key.value(), c.texture, false, c.diags.items());
    });
    cache.prune();
    for (Cube& c : cubes) {
      b.diags.append(c.diags);
      if (c.ok) {
        (c.name == std::string("sky_day") ? sky.day_cubemap : sky.night_cubemap) = uint32_t(textures.size());
        textures.push_back(std::move(c.texture));
      } else {
        b.diags.warn(scene.file.string(), 0, std::string(c.name == std::string("sky_day") ? "day" : "night") +
                                                  " sky could not be cooked; the viewer draws a plain gradient");
      }
    }
    for (int c = 0; c < 3; ++c) {
      sky.day_ambient[c] = scene.day_ambient[c];
      sky.night_ambient[c] = scene.night_ambient[c];
      sky.night_sun_color[c] = scene.moon_color[c];
    }
    if (!textures.empty()) write_textures(pack, textures);
    pack.add_row(sky);
    report_textures(b.report, textures);
  }
  pack::SceneSettings set{};
  for (int c = 0; c < 3; ++c) {
    set.camera_position[c] = scene.camera_position[c];
    set.camera_target[c] = scene.camera_target[c];
    set.fog_color[c] = scene.fog_color[c];
  }
  set.fov_y_degrees = scene.fov_y;
  set.near_plane = scene.near_plane;
  set.far_plane = scene.far_plane;
  set.move_speed = scene.move_speed;
  set.fog_density = scene.fog_density;
  set.fog_density_step = scene.fog_density_step;
  set.fog_enabled = scene.fog_enabled;
  set.rain_enabled = scene.rain_enabled;
  set.rain_drop_count = scene.rain_drops;
  set.rain_speed = scene.rain_speed;
  set.rain_radius = scene.rain_radius;
  set.tour_speed = scene.tour_speed;
  set.start_at_night = scene.start_at_night;
  set.haze_distance = scene.haze_distance;
  pack.add_row(set);
  // Where the free-flight camera may go (a model's scene: no box; a model has no ground).
  pack::CameraBounds cam{};
  if (scene.camera_bounds) {
    for (int c = 0; c < 3; ++c) {
      cam.min[c] = scene.camera_bounds->first[c];
      cam.max[c] = scene.camera_bounds->second[c];
    }
    cam.flags = pack::kCameraBox;
  }
  cam.clearance = scene.camera_clearance;
  pack.add_row(cam);

  std::vector<pack::PackRef> refs;
  for (const PackReport& r : others) {
    pack::PackRef ref{};
    ref.file = pack.add_string(r.file);
    ref.kind = uint16_t(r.file == "static.mpk"    ? pack::PackKind::Static
                        : r.file == "trees.mpk"   ? pack::PackKind::Trees
                        : r.file == "balloon.mpk" ? pack::PackKind::Balloon
                                                  : pack::PackKind::Model);
    ref.content_hash = r.content_hash;
    ref.file_size = r.bytes;
    refs.push_back(ref);
  }
  pack.add_table<pack::PackRef>(refs);
  (void)st;
  finish(pack, b);
  return b;
}

// A scene for one model: a sun, a camera that frames it and a tour that circles it.
SceneDesc scene_for_model(const glm::vec3& lo, const glm::vec3& hi) {
  SceneDesc d;
  const glm::vec3 center = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 0.01f);
  const float dist = radius / std::tan(glm::radians(30.0f)) * 1.1f;
  d.camera_position = center + glm::vec3(0.6f, 0.35f, 0.75f) * (dist / glm::length(glm::vec3(0.6f, 0.35f, 0.75f)));
  d.camera_target = center;
  d.near_plane = std::max(dist * 0.002f, 1e-4f);
  d.far_plane = dist * 20.0f;
  d.move_speed = radius;
  d.tour_speed = radius * 0.5f;
  d.fog_density = 0.5f / (dist * 4.0f);
  d.fog_density_step = d.fog_density * 0.25f;
  for (int i = 0; i <= 8; ++i) {
    const float a = float(i) / 8.0f * 6.2831853f;
    d.tour.push_back({center + glm::vec3(std::cos(a) * dist, radius * 0.5f, std::sin(a) * dist), center});
  }
  LightDesc sun;
  sun.name = "Sun";
  sun.type = pack::LightType::Directional;
  sun.color = glm::vec3(1.0f, 0.96f, 0.88f);
  sun.intensity = 3.0f;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -0.8f, -0.45f));
  d.lights.push_back(sun);
  return d;
}

// ---- The incremental cache -----------------------------------------------------------------

// An input as the cache last saw it: its content hash ("" if it was missing), and its size and
// modification time. A file whose size and time are unchanged is taken as unchanged, as make
// and git do; any other file is hashed again, so a touched but identical file costs a hash and
// no cook. A time too close to the moment it was hashed is not trusted (mtime_ns 0): a write in
// the same clock tick would not change it.
struct InputStamp {
  std::string path, hash;
  uint64_t size = 0;
  int64_t mtime_ns = 0;
};

struct CacheEntry {
  std::string key;
  std::string pack_hash;
  std::vector<InputStamp> inputs;
};

bool stat_file(const fs::path& p, uint64_t& size, int64_t& mtime_ns) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return false;
  size = uint64_t(st.st_size);
  mtime_ns = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return true;
}

const char* kCacheFile = ".meadow-cook-cache.json";

// The cache file: what every pack was cooked from, and for which input and settings.
struct Cache {
  std::map<std::string, CacheEntry> packs;
  std::string input;     // the scene description or model, absolute
  std::string settings;  // settings_key() of that cook
  // The scene description's own stamp. It is no pack's input: each pack's key covers the part
  // of it that the pack reads, so a moved tree leaves static.mpk up to date. An unchanged
  // description lets a cook with nothing to do finish without parsing it.
  std::vector<InputStamp> description;
};

Cache load_cache(const fs::path& dir) {
  Cache out;
  std::ifstream f(dir / kCacheFile);
  if (!f) return out;
  try {
    json j = json::parse(f);
    if (j.value("cooker", "") != cooker_version()) return out;
    out.input = j.value("input", "");
    out.settings = j.value("settings", "");
    for (auto& in : j.value("description", json::array())) {
      InputStamp s{in.at(0).get<std::string>(), in.at(1).get<std::string>()};
      s.size = in.at(2).get<uint64_t>();
      s.mtime_ns = in.at(3).get<int64_t>();
      out.description.push_back(std::move(s));
    }
    for (auto& [name, e] : j.at("packs").items()) {
      CacheEntry c;
      c.key = e.at("key").get<std::string>();
      c.pack_hash = e.at("pack_hash").get<std::string>();
      for (auto& in : e.at("inputs")) {
        InputStamp s{in.at(0).get<std::string>(), in.at(1).get<std::string>()};
        s.size = in.at(2).get<uint64_t>();
        s.mtime_ns = in.at(3).get<int64_t>();
        c.inputs.push_back(std::move(s));
      }
      out.packs[name] = c;
    }
  } catch (const std::exception&) {
    out = Cache{};  // a damaged cache only costs a full cook
  }
  return out;
}

pack::Status write_cache(const fs::path& dir, const Cache& cache, bool sync) {
  json description = json::array();
  for (const InputStamp& s : cache.description) description.push_back({s.path, s.hash, s.size, s.mtime_ns});
  json cj = {{"cooker", cooker_version()}, {"input", cache.input}, {"settings", cache.settings},
             {"description", description}, {"packs", json::object()}};
  for (const auto& [name, e] : cache.packs) {
    json in = json::array();
    for (const InputStamp& s : e.inputs) in.push_back({s.path, s.hash, s.size, s.mtime_ns});
    cj["packs"][name] = {{"key", e.key}, {"pack_hash", e.pack_hash}, {"inputs", in}};
  }
  const std::string text = cj.dump(1);
  return pack::write_file_atomic(dir / kCacheFile, {reinterpret_cast<const uint8_t*>(text.data()), text.size()},
                                 {.sync = sync});
}

// Writes the cache merged with the one on disk now, under an exclusive lock: the entries of
// the packs this cook `owns` are replaced (or dropped, when it has none for them), the others'
// are kept. So cooks of different packs of one folder side by side (`--only`, as Ninja runs
// them) do not undo each other. A cache of another input or settings is replaced whole.
pack::Status update_cache(const fs::path& dir, const Cache& mine, const std::set<std::string>& owns, bool sync) {
  const fs::path lock_path = dir / ".meadow-cook-cache.lock";
  const int fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd >= 0) ::flock(fd, LOCK_EX);  // without a lock file the merge is still right when alone
  Cache merged = load_cache(dir);
  if (merged.input != mine.input || merged.settings != mine.settings) merged = Cache{};
  merged.input = mine.input;
  merged.settings = mine.settings;
  merged.description = mine.description;
  for (const std::string& name : owns) {
    if (auto it = mine.packs.find(name); it != mine.packs.end()) merged.packs[name] = it->second;
    else merged.packs.erase(name);
  }
  pack::Status status = write_cache(dir, merged, sync);
  if (fd >= 0) ::close(fd);  // closing releases the lock
  return status;
}

// The size and time to record for a file just hashed, if they can be trusted: the file held
// still while it was hashed (`before` is its stat from just before), and its time is well in
// the past (two seconds covers filesystems that keep whole or even seconds).
void stamp(InputStamp& s, bool statted, uint64_t size_before, int64_t before) {
  uint64_t size_after = 0;
  int64_t after = 0;
  const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count();
  const bool trusted = statted && stat_file(s.path, size_after, after) && size_after == size_before &&
                       after == before && now_ns - after > 2'000'000'000;
  s.size = trusted ? size_before : 0;
  s.mtime_ns = trusted ? before : 0;
}

std::vector<InputStamp> hash_inputs(std::vector<fs::path> files) {
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  std::vector<InputStamp> out;
  for (const fs::path& f : files) {
    InputStamp s{f.string(), ""};
    uint64_t size = 0;
    int64_t mtime = 0;
    const bool statted = stat_file(f, size, mtime);
    bool exists = false;
    const uint64_t h = hash_file(f, exists);
    if (exists) {
      s.hash = hex(h);
      stamp(s, statted, size, mtime);
    }
    out.push_back(std::move(s));
  }
  return out;
}

// Whether the pack recorded by `e` is on disk and was cooked with `key` from inputs that did
// not change. An input hashed again and found unchanged gets a fresh stamp in `e` (and
// `*restamped` is set), so that the next check need not read it.
// Whether every recorded input still has the content it was hashed with. An input hashed
// again and found unchanged gets a fresh stamp (and `*restamped` is set).
bool inputs_unchanged(std::vector<InputStamp>& inputs, bool* restamped) {
  for (InputStamp& in : inputs) {
    uint64_t size = 0;
    int64_t mtime = 0;
    const bool statted = stat_file(in.path, size, mtime);
    if (in.mtime_ns != 0 && !in.hash.empty() && statted && size == in.size && mtime == in.mtime_ns)
      continue;  // unchanged since it was hashed
    bool exists = false;
    const uint64_t now = hash_file(in.path, exists);
    if ((exists ? hex(now) : "") != in.hash) return false;
    if (exists) {
      const int64_t old = in.mtime_ns;
      stamp(in, statted, size, mtime);
      if (restamped && in.mtime_ns != old) *restamped = true;
    }
  }
  return true;
}

// The header of a pack on disk that is whole: a pack of this format whose file is as long as
// its header says (one cut short by a crash before an unsynced write reached the disk is not).
bool whole_pack_header(const fs::path& pack_path, pack::FileHeader& h) {
  std::ifstream f(pack_path, std::ios::binary);
  h = pack::FileHeader{};
  if (!f || !f.read(reinterpret_cast<char*>(&h), sizeof h)) return false;
  if (std::memcmp(h.magic, pack::kMagic, sizeof pack::kMagic) != 0 || h.version != pack::kFormatVersion) return false;
  std::error_code ec;
  return fs::file_size(pack_path, ec) == h.file_size && !ec;
}

bool up_to_date(CacheEntry& e, const std::string& key, const fs::path& pack_path, bool* restamped = nullptr) {
  if (e.key != key) return false;
  pack::FileHeader h;
  if (!whole_pack_header(pack_path, h) || hex(h.content_hash) != e.pack_hash) return false;
  return inputs_unchanged(e.inputs, restamped);
}

// Whether `path` already holds exactly `bytes`, so that writing them would change nothing
// but the file's identity (and make an open viewer reload it).
bool holds(const fs::path& path, const std::vector<uint8_t>& bytes) {
  std::error_code ec;
  if (fs::file_size(path, ec) != bytes.size() || ec) return false;
  std::vector<uint8_t> now;
  std::string why;
  return read_file(path, now, why) && now == bytes;
}

// The report of a pack the cache found current; its inputs go to `inputs` (for the depfile).
PackReport current_report(const std::string& file, const CacheEntry& e, const fs::path& dir,
                          std::vector<fs::path>& inputs) {
  PackReport r;
  r.file = file;
  r.cooked = false;
  r.content_hash = std::stoull(e.pack_hash, nullptr, 16);
  std::error_code ec;
  r.bytes = fs::file_size(dir / file, ec);
  for (const auto& in : e.inputs) inputs.emplace_back(in.path);
  return r;
}

// What besides the scene description decides the bytes of every pack.
std::string settings_key(const CookSettings& st) {
  json k = {{"cooker", cooker_version()}, {"format", pack::kFormatVersion}, {"compress", st.compress},
            {"textures", st.compress_textures ? kTextureEncoder : "rgba8"}, {"tile", st.static_tile_size}, {"overdraw", st.overdraw_threshold}};
  const std::string text = k.dump();
  return hex(pack::hash_bytes({reinterpret_cast<const uint8_t*>(text.data()), text.size()}));
}

std::string key_of(const std::string& what, const json& desc, const CookSettings& st) {
  json k = {{"cooker", cooker_version()}, {"format", pack::kFormatVersion}, {"pack", what}, {"desc", desc},
            {"compress", st.compress}, {"textures", st.compress_textures ? kTextureEncoder : "rgba8"},
            {"tile", st.static_tile_size}, {"overdraw", st.overdraw_threshold}};
  const std::string s = k.dump();
  return hex(pack::hash_bytes({reinterpret_cast<const uint8_t*>(s.data()), s.size()}));
}

}  // namespace

CookResult cook(const CookSettings& st, const PackCallback& on_pack) {
  const auto t0 = Clock::now();
  CookResult result;
  auto finish_with = [&](CookResult::Status s) {
    result.status = s;
    result.seconds = since(t0);
    return result;
  };

  std::string ext = st.input.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  const bool model_mode = ext != ".json";

  // Every input of the cook, once each, in order (the depfile's list).
  auto finish_inputs = [&] {
    if (!model_mode) result.inputs.push_back(st.input);
    std::sort(result.inputs.begin(), result.inputs.end());
    result.inputs.erase(std::unique(result.inputs.begin(), result.inputs.end()), result.inputs.end());
  };
  const std::string input_id = fs::absolute(st.input).lexically_normal().string();
  // What a killed cook left behind (its temporary packs, up to the size of a pack each, and
  // texture cache entries); those of a cook running now into the same folder stay.
  std::error_code ec_clean;
  result.stale_temporaries_removed = pack::remove_stale_temporaries(st.out_dir);
  for (fs::directory_iterator it(texture_cache_root(st.out_dir), ec_clean), end; !ec_clean && it != end; it.increment(ec_clean))
    if (it->is_directory()) result.stale_temporaries_removed += pack::remove_stale_temporaries(it->path());
  Cache loaded = st.force ? Cache{} : load_cache(st.out_dir);
  std::error_code ec;

  // Nothing to do? When the cache is of this input with these settings, the description is
  // unchanged (and with it every key) and every pack it records is current, the cook is over
  // before the description is parsed.
  if (st.only.empty() && !loaded.packs.empty() && loaded.packs.count("scene.mpk") && loaded.input == input_id &&
      loaded.settings == settings_key(st) && (model_mode || !loaded.description.empty())) {
    bool restamped = false;
    bool current = inputs_unchanged(loaded.description, &restamped);
    for (auto& [name, e] : loaded.packs) current = current && up_to_date(e, e.key, st.out_dir / name, &restamped);
    if (current) {
      for (const char* name : {"model.mpk", "static.mpk", "trees.mpk", "balloon.mpk", "scene.mpk"})
        if (auto it = loaded.packs.find(name); it != loaded.packs.end())
          result.packs.push_back(current_report(name, it->second, st.out_dir, result.inputs));
      finish_inputs();
      std::set<std::string> all;
      for (const auto& [name, e] : loaded.packs) all.insert(name);
      if (restamped)
        if (pack::Status w = update_cache(st.out_dir, loaded, all, st.sync); !w)
          result.diags.warn((st.out_dir / kCacheFile).string(), 0, "cannot write the cook cache: " + w.error().message);
      if (on_pack)
        for (const PackReport& r : result.packs) on_pack(r);
      return finish_with(CookResult::Status::Ok);
    }
  }

  if (model_mode && !st.only.empty()) {
    result.diags.error(st.input.string(), 0, "--only cooks one pack of a scene description, not of a model");
    return finish_with(CookResult::Status::BadInput);
  }
  // The description's stamp, taken before it is parsed: should it change in between, the
  // stamp is of the older bytes and the next cook parses it again.
  const std::vector<InputStamp> description = model_mode ? std::vector<InputStamp>{} : hash_inputs({st.input});
  SceneDesc scene;
  if (!model_mode && !parse_scene(st.input, scene, result.diags)) return finish_with(CookResult::Status::BadInput);

  fs::create_directories(st.out_dir, ec);
  if (ec || !fs::is_directory(st.out_dir, ec)) {
    result.diags.error(st.out_dir.string(), 0, "cannot create output folder: " + ec.message());
    return finish_with(CookResult::Status::OutputError);
  }
  auto cache = std::move(loaded.packs);  // with any stamps the check above refreshed
  Cache next;
  next.input = input_id;
  next.settings = settings_key(st);
  // Only a cook of every pack vouches for the whole description: after a cook of one pack
  // (--only) the others' keys are unchecked, so the next whole cook parses and checks them.
  if (st.only.empty()) next.description = description;
  auto& next_cache = next.packs;

  // The geometry packs, described so that they can be keyed and built independently.
  struct Job {
    std::string file;
    std::string key;
    std::function<Built()> build;
  };
  std::vector<Job> jobs;
  if (model_mode) {
    json desc = {{"model", fs::absolute(st.input).lexically_normal().string()}};
    jobs.push_back({"model.mpk", key_of("model", desc, st),
                    [&] { return build_static({st.input}, st, pack::PackKind::Model, "model.mpk", 0.0f); }});
  } else {
    jobs.push_back({"static.mpk", key_of("static", scene.static_json, st),
                    [&] { return build_static(scene.static_sources, st, pack::PackKind::Static, "static.mpk", st.static_tile_size, &scene); }});
    if (!scene.prototypes.empty())
      jobs.push_back({"trees.mpk", key_of("trees", scene.trees_json, st), [&] { return build_trees(scene, st); }});
    if (!scene.balloon_sources.empty())
      jobs.push_back({"balloon.mpk", key_of("balloon", scene.balloon_json, st), [&] { return build_balloon(scene, st); }});
  }

  // --only: one pack. A geometry pack is cooked alone; the scene pack takes the others'
  // content hashes from their files, which must be there already (a build system orders the
  // steps: scene.mpk's depends on the others').
  const bool scene_step = st.only.empty() || st.only == "scene";
  std::vector<PackReport> on_disk;
  if (!st.only.empty()) {
    std::vector<Job> kept;
    for (Job& j : jobs) {
      if (j.file == st.only + ".mpk") {
        kept.push_back(std::move(j));
      } else if (st.only == "scene") {
        const fs::path path = st.out_dir / j.file;
        pack::FileHeader h;
        if (!whole_pack_header(path, h)) {
          result.diags.error(path.string(), 0, "not cooked yet (or not whole): scene.mpk records its content hash; cook it first with --only " +
                                                   j.file.substr(0, j.file.size() - 4));
          continue;
        }
        PackReport r;
        r.file = j.file;
        r.content_hash = h.content_hash;
        r.bytes = h.file_size;
        on_disk.push_back(r);
      }
    }
    if (result.diags.has_errors()) return finish_with(CookResult::Status::BadInput);
    if (kept.empty() && st.only != "scene") {
      result.diags.error(st.input.string(), 0, "the scene has no " + st.only + " group: nothing to cook for --only " + st.only);
      return finish_with(CookResult::Status::BadInput);
    }
    jobs = std::move(kept);
  }

  std::vector<Built> built(jobs.size());
  std::vector<bool> skip(jobs.size(), false);
  for (size_t i = 0; i < jobs.size(); ++i) {
    auto it = cache.find(jobs[i].file);
    skip[i] = it != cache.end() && up_to_date(it->second, jobs[i].key, st.out_dir / jobs[i].file);
  }
  // Packs in parallel; each pack also spreads its own work over the jobs.
  parallel_for(jobs.size(), std::max(1u, std::min<unsigned>(st.jobs, unsigned(jobs.size()))), [&](size_t i) {
    if (skip[i]) return;
    built[i] = jobs[i].build();
  });

  bool ok = true;
  std::vector<PackReport> geometry_reports;
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (skip[i]) {
      next_cache[jobs[i].file] = cache[jobs[i].file];
      geometry_reports.push_back(current_report(jobs[i].file, cache[jobs[i].file], st.out_dir, result.inputs));
      continue;
    }
    result.diags.append(built[i].diags);
    ok &= built[i].ok && !built[i].diags.has_errors();
    built[i].report.cooked = true;
    geometry_reports.push_back(built[i].report);
    result.inputs.insert(result.inputs.end(), built[i].inputs.begin(), built[i].inputs.end());
  }
  if (!ok) return finish_with(CookResult::Status::BadInput);

  // The scene pack names the others by content hash, so it is keyed on them too.
  const std::vector<PackReport>& named = st.only == "scene" ? on_disk : geometry_reports;
  json scene_desc = model_mode ? json{{"model", "orbit"}} : scene.scene_json;
  json hashes = json::array();
  for (const PackReport& r : named) hashes.push_back({r.file, hex(r.content_hash)});
  const std::string scene_key = key_of("scene", {{"desc", scene_desc}, {"packs", hashes}}, st);
  Built scene_built;
  bool scene_skip = !scene_step;
  if (auto it = cache.find("scene.mpk"); scene_step && it != cache.end())
    scene_skip = up_to_date(it->second, scene_key, st.out_dir / "scene.mpk");
  if (!scene_step) {
    // Another step cooks the scene pack.
  } else if (!scene_skip) {
    if (model_mode) {
      if (skip[0]) {  // the model pack on disk, whose content hash the cache just matched
        pack::ReadOptions hashed;
        hashed.verify_checksums = false;
        if (auto p = pack::Pack::open(st.out_dir / jobs[0].file, hashed); p.ok())
          mesh_bounds(*p, built[0].bounds_lo, built[0].bounds_hi);
      }
      scene = scene_for_model(built[0].bounds_lo, built[0].bounds_hi);
      scene.file = st.input;
    }
    scene_built = build_scene_pack(scene, named, st);
    result.diags.append(scene_built.diags);
    if (!scene_built.ok || scene_built.diags.has_errors()) return finish_with(CookResult::Status::BadInput);
    scene_built.report.cooked = true;
    result.inputs.insert(result.inputs.end(), scene_built.inputs.begin(), scene_built.inputs.end());
  } else {
    scene_built.report = current_report("scene.mpk", cache["scene.mpk"], st.out_dir, result.inputs);
    next_cache["scene.mpk"] = cache["scene.mpk"];
  }
  finish_inputs();

  // Everything is built and valid: write, each pack atomically, the scene pack last so that a
  // viewer never sees a scene naming packs that are not there yet.
  // A pack whose bytes are already on disk is left as it is: same file, same identity.
  auto write_one = [&](Built& b, const std::string& key, const std::vector<fs::path>& inputs) {
    const fs::path path = st.out_dir / b.report.file;
    b.report.rewritten = !holds(path, b.bytes);
    if (b.report.rewritten)
      if (pack::Status s = pack::write_file_atomic(path, b.bytes, {.sync = st.sync}); !s) {
        result.diags.error(path.string(), 0, s.error().message);
        return false;
      }
    next_cache[b.report.file] = CacheEntry{key, hex(b.report.content_hash), hash_inputs(inputs)};
    return true;
  };
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (skip[i]) continue;
    if (!write_one(built[i], jobs[i].key, built[i].inputs)) return finish_with(CookResult::Status::OutputError);
  }
  if (scene_step && !scene_skip && !write_one(scene_built, scene_key, scene_built.inputs))
    return finish_with(CookResult::Status::OutputError);

  std::set<std::string> owns;
  for (const Job& j : jobs) owns.insert(j.file);
  if (scene_step) owns.insert("scene.mpk");
  if (st.only == "scene")  // the groups the scene no longer has: their entries go
    for (const char* group : {"static.mpk", "trees.mpk", "balloon.mpk"})
      if (std::none_of(on_disk.begin(), on_disk.end(), [&](const PackReport& r) { return r.file == group; }))
        owns.insert(group);
  if (st.only.empty()) owns.insert({"model.mpk", "static.mpk", "trees.mpk", "balloon.mpk"});  // a group removed
  if (pack::Status s = update_cache(st.out_dir, next, owns, st.sync); !s)
    result.diags.warn((st.out_dir / kCacheFile).string(), 0, "cannot write the cook cache: " + s.error().message);

  for (size_t i = 0; i < jobs.size(); ++i)
    if (!skip[i]) geometry_reports[i].rewritten = built[i].report.rewritten;
  for (const PackReport& r : geometry_reports) result.packs.push_back(r);
  if (scene_step) result.packs.push_back(scene_built.report);
  if (on_pack)
    for (const PackReport& r : result.packs) on_pack(r);
  return finish_with(CookResult::Status::Ok);
}

std::string report_json(const CookSettings& st, const CookResult& r) {
  json j;
  j["cooker"] = cooker_version();
  j["input"] = st.input.string();
  j["output"] = st.out_dir.string();
  j["seconds"] = r.seconds;
  j["status"] = r.status == CookResult::Status::Ok ? "ok" : r.status == CookResult::Status::BadInput ? "bad-input" : "output-error";
  json diags = json::array();
  for (const Diagnostic& d : r.diags.items()) diags.push_back(d.format());
  j["diagnostics"] = diags;
  json packs = json::array();
  for (const PackReport& p : r.packs) {
    json pj;
    pj["file"] = p.file;
    pj["cooked"] = p.cooked;
    if (p.cooked) pj["rewritten"] = p.rewritten;
    pj["bytes"] = p.bytes;
    pj["content_hash"] = hex(p.content_hash);
    if (p.cooked) {
      const GeometryStats& g = p.geometry;
      pj["vertices"] = g.vertices;
      pj["triangles"] = g.triangles;
      pj["batches"] = g.batches;
      pj["vertex_bytes"] = g.vertex_bytes;
      pj["index_bytes"] = g.index_bytes;
      pj["bytes_per_vertex"] = g.vertices ? double(g.vertex_bytes) / double(g.vertices) : 0.0;
      pj["bytes_per_triangle"] = g.triangles ? double(g.index_bytes) / double(g.triangles) : 0.0;
      pj["quantized_positions"] = g.quantized_positions;
      pj["index_size"] = g.index32 ? 4 : 2;
      // before: welded source order; optimized: after the optimizers; stored: what the pack
      // holds after quantized vertices were welded once more.
      pj["acmr"] = {{"before", p.mesh.acmr_before}, {"optimized", p.mesh.acmr_after}, {"stored", g.acmr}};
      pj["atvr"] = {{"before", p.mesh.atvr_before}, {"optimized", p.mesh.atvr_after}, {"stored", g.atvr}};
      pj["overdraw"] = {{"before", p.mesh.overdraw_before}, {"after", p.mesh.overdraw_after}};
      pj["welded"] = {{"corners", p.mesh.corners}, {"vertices", p.mesh.vertices}};
      pj["textures"] = p.textures;
      pj["texture_bytes"] = p.texture_bytes;
      json tex = json::array();
      for (const TextureReport& t : p.texture_details) {
        json tj = {{"name", t.name}, {"format", t.format}, {"bytes", t.bytes}, {"rgba8_bytes", t.rgba8_bytes},
                   {"encode_ms", t.encode_ms}};
        if (!t.fit.empty()) tj["fit"] = t.fit;
        // JSON has no infinity: a texture stored as it came has no PSNR to give.
        if (std::isfinite(t.psnr_db)) tj["psnr_db"] = t.psnr_db;
        else tj["psnr_db"] = nullptr;
        if (t.cutout) tj["max_coverage_error"] = t.max_coverage_error;
        if (!t.kept_rgba8.empty()) tj["kept_rgba8"] = t.kept_rgba8;
        if (t.cached) tj["cached"] = true;
        tex.push_back(tj);
      }
      if (!tex.empty()) pj["texture_details"] = tex;
      pj["instances"] = p.instances;
      pj["lights"] = p.lights;
      pj["tour_samples"] = p.tour_samples;
      pj["path_samples"] = p.path_samples;
      json lods = json::object();
      for (const auto& [name, ls] : p.lods) {
        json a = json::array();
        for (const LodReport& l : ls)
          a.push_back({{"lod", l.lod}, {"triangles", l.triangles}, {"error", l.error}, {"sloppy", l.sloppy}, {"far_form", l.far_form}});
        lods[name] = a;
      }
      if (!p.lods.empty()) pj["lods"] = lods;
      pj["notes"] = p.notes;
      json stages = json::object();
      for (const auto& [name, sec] : p.stage_seconds) stages[name] = sec;
      pj["stage_seconds"] = stages;
    }
    packs.push_back(pj);
  }
  j["packs"] = packs;
  return j.dump(2);
}

}  // namespace meadow::cook
