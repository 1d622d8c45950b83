// The cook driver: a scene description (or one model) in, a folder of packs out.
// Incremental (a cache of input hashes in the output folder), deterministic whatever the
// number of jobs, and all-or-nothing: packs are built in memory, validated, and only then
// written, each atomically, so a failed cook leaves the previous packs as they were.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "meadow/cook/diagnostics.h"
#include "meadow/cook/geometry.h"
#include "meadow/cook/scene.h"

namespace meadow::cook {

struct CookSettings {
  std::filesystem::path input;    // scene.json, or a .obj/.gltf/.glb model
  std::filesystem::path out_dir;  // created when missing
  unsigned jobs = 1;
  bool force = false;     // ignore the cache (and re-encode every texture)
  // Keep encoded textures in OUT/.meadow-cook-cache.d, so that a pack cooked again for another
  // reason reads its unchanged textures back (see texture_cache.h).
  bool texture_cache = true;
  // Cook one pack of a scene: "static", "trees", "balloon" or "scene" (empty: every pack). The
  // scene pack's step reads the others' content hashes from their files, so it runs after them.
  std::string only;
  bool compress = true;   // meshopt codecs for vertices and indices
  bool compress_textures = true;  // BCn block compression for textures (else RGBA8)
  float static_tile_size = 32.0f;  // metres; static geometry is split into tiles this size
  // How much ACMR the overdraw optimizer may trade away on cutout and blended geometry; opaque
  // geometry keeps its vertex cache order (see process_options in cook.cpp).
  float overdraw_threshold = 1.05f;
  bool analyze_overdraw = true;      // the report's figures: overdraw, and ACMR and ATVR before optimizing
  // fsync each pack before it replaces the old one. Off by default, as build tools do: a pack
  // replaced by rename is whole for every reader whatever happens to the cooker, and one a
  // machine crash left empty or stale fails the cache's content-hash check and is cooked again.
  bool sync = false;
};

struct LodReport {
  uint32_t lod = 0;
  uint64_t triangles = 0;
  float error = 0;  // worst relative error among the prototype's batches at this LOD
  bool sloppy = false;
  bool far_form = false;  // this LOD is the prototype's far form, not a simplification
};

struct TextureReport {
  std::string name;
  std::string format;   // as stored: BC1, BC3, BC5, RGBA8
  uint64_t bytes = 0;   // every face and mip, as stored
  uint64_t rgba8_bytes = 0;
  double psnr_db = 0;   // mip 0 against RGBA8; inf when stored RGBA8
  double encode_ms = 0;
  std::string fit;  // squish's colour fit: "range" or "cluster" (empty when stored RGBA8)
  double max_coverage_error = 0;  // cutout textures: worst over the mips
  bool cutout = false;
  std::string kept_rgba8;  // why compression was refused, or empty
  bool cached = false;  // read back from the texture cache (encode_ms is the first cook's)
};

struct PackReport {
  std::string file;  // e.g. "static.mpk"
  bool cooked = false;  // false: up to date, skipped
  bool rewritten = false;  // cooked and written; false when the file already held these bytes
  uint64_t bytes = 0;
  uint64_t content_hash = 0;
  GeometryStats geometry;
  MeshStats mesh;
  std::map<std::string, std::vector<LodReport>> lods;  // per tree prototype
  uint64_t texture_bytes = 0;
  uint32_t textures = 0;
  std::vector<TextureReport> texture_details;
  uint64_t instances = 0, lights = 0, tour_samples = 0, path_samples = 0;
  std::vector<std::string> notes;  // what the cooker decided, e.g. inferred cutout
  std::vector<std::pair<std::string, double>> stage_seconds;
};

struct CookResult {
  enum class Status { Ok, BadInput, OutputError } status = Status::Ok;
  Diagnostics diags;
  std::vector<PackReport> packs;
  double seconds = 0;
  std::vector<std::filesystem::path> inputs;  // every file the cook read
  size_t stale_temporaries_removed = 0;  // left in the output folder by a killed cook
};

// Called once per pack as it is finished (from the calling thread, in pack order).
using PackCallback = std::function<void(const PackReport&)>;

CookResult cook(const CookSettings& settings, const PackCallback& on_pack = {});

// The report as JSON text (the --report file).
std::string report_json(const CookSettings& settings, const CookResult& result);

// The tour as a smooth path through the waypoints (Catmull-Rom), resampled every `spacing`
// metres of arc length; time is arc length over `speed`.
std::vector<pack::TourSample> bake_tour(const std::vector<WaypointDesc>& waypoints, float speed,
                                        float spacing);

// Whether `input` is a scene description (scene.json, by its extension in any case) rather
// than a model: the one rule meadow-cook and cook() both go by.
bool is_scene_description(const std::filesystem::path& input);

// Version string that takes part in every cache key: a new cooker re-cooks everything.
const char* cooker_version();

}  // namespace meadow::cook
