// What the pack builders share, and the table of them the driver (cook.cpp) runs.
//
// A builder makes one kind of pack in memory: it reads its part of the scene description and
// its sources, and returns the pack's bytes, its report, the files it read and its messages
// (Built). Each builder is declared next to its code as a PackBuilderSpec, with the part of the
// description its cache key covers; the driver plans, skips what is up to date, builds and
// writes, and knows no pack by name.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "meadow/cook/cook.h"
#include "meadow/cook/source.h"
#include "meadow/pack/reader.h"
#include "meadow/pack/writer.h"

namespace meadow::cook {

using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// JSON text of `j` whose strings may hold bytes that are not UTF-8 (a file's name, a material's
// name from an OBJ): those are written as U+FFFD instead of stopping the cook. The cache then
// misses for such a name (its recorded path no longer names the file) and cooks again.
inline std::string json_text(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

// v as 16 hex digits, as cache keys and content hashes are written.
std::string hex(uint64_t v);

// Runs f(0..n-1) on up to `jobs` threads. Results must be written by index so that the
// outcome does not depend on scheduling.
void parallel_for(size_t n, unsigned jobs, const std::function<void(size_t)>& f);

// One pack, built in memory.
struct Built {
  PackReport report;
  std::vector<uint8_t> bytes;
  Diagnostics diags;
  std::vector<std::filesystem::path> inputs;
  glm::vec3 bounds_lo{0}, bounds_hi{0};  // around its meshes, for framing a model
  bool ok = true;
};

// Times a stage of a pack's build into its report; a stage run in several steps adds up under
// its one name.
class Stage {
 public:
  Stage(PackReport& r, const char* name) : r_(r), name_(name), t_(Clock::now()) {}
  ~Stage();
  Stage(const Stage&) = delete;
  Stage& operator=(const Stage&) = delete;

 private:
  PackReport& r_;
  const char* name_;
  Clock::time_point t_;
};

// Serializes `pack` into b.bytes and checks it with the pack reader; fills the report's size,
// content hash and the meshes' bounds.
void finish(pack::PackBuilder& pack, Built& b, unsigned jobs = 1);

// The box around every mesh of a pack (zero when it has none).
void mesh_bounds(const pack::Pack& p, glm::vec3& lo, glm::vec3& hi);

// World-space triangles of one node, appended to `out`.
void append_node(const SourceModel& m, const SourceNode& node, const glm::mat4& extra, Triangles& out);

// Imports every source; the files read go to b.inputs, problems to b.diags.
bool import_all(const std::vector<std::filesystem::path>& sources, std::vector<SourceModel>& models, Built& b);

// An instance of `mesh` placed by `m`, with the world bounds of its local box [lo, hi].
pack::Instance place_instance(uint32_t mesh, const glm::mat4& m, const glm::vec3& lo, const glm::vec3& hi);

// How a batch of a material of this alpha mode is optimized (see builder.cpp).
ProcessOptions process_options(const CookSettings& st, pack::AlphaMode mode);

// Static-like geometry into `pack` (materials, batches, instances): a mesh placed by one node
// is baked into world space, merged per material and split into tiles of `tile` metres (0: a
// model, sized and tiled automatically); a mesh placed by several nodes stays one mesh with an
// instance per node (merged.cpp). `model_meshes`: when not empty, a name for each model, and
// each model's triangles go, untiled and unshared, into the one mesh of its name (the rigs: each
// moves as one). Returns the meshes' names in the pack's order (empty on an error).
std::vector<std::string> build_merged(const std::vector<SourceModel>& models, float tile, const CookSettings& st,
                                      pack::PackBuilder& pack, Built& b,
                                      const std::vector<std::string>& model_meshes = {});

// A geometry pack kind a cook can make, declared beside its builder.
struct PackBuilderSpec {
  pack::PackKind kind;
  // Whether this input has such a pack: a scene description may leave a group out; a model
  // (scene == nullptr) has only the model pack.
  bool (*present)(const SceneDesc* scene);
  // Everything of the input the builder reads besides its source files (whose contents the
  // cache stamps on their own): the pack's key is made of this and the settings, so the part
  // a builder reads and the part its key covers are written down in one place.
  nlohmann::json (*key_inputs)(const SceneDesc* scene, const CookSettings& st);
  Built (*build)(const SceneDesc* scene, const CookSettings& st);
};

// The geometry packs, in the order they are cooked and reported (static_pack.cpp,
// trees_pack.cpp, balloon_pack.cpp).
extern const PackBuilderSpec kModelPack, kStaticPack, kTreesPack, kBalloonPack;

// The scene pack (scene_pack.cpp): lights, the baked tour, the sky, the settings and the
// other packs by content hash. `others` are the geometry packs it names; its key covers the
// description's scene part (scene == nullptr: a model's orbit) and their content hashes.
nlohmann::json scene_pack_key_inputs(const SceneDesc* scene, const std::vector<PackReport>& others);
Built build_scene_pack(const SceneDesc& scene, const std::vector<PackReport>& others, const CookSettings& st);

// A scene for one model: a sun, a camera that frames it and a tour that circles it.
SceneDesc scene_for_model(const glm::vec3& lo, const glm::vec3& hi);

// The cache key of a pack: what it is, the inputs it reads, the cooker and the settings that
// decide its bytes.
std::string pack_key(pack::PackKind kind, const nlohmann::json& inputs, const CookSettings& st);

// The settings part of every key, for the cache's check that a cook had the same settings.
std::string settings_key(const CookSettings& st);

}  // namespace meadow::cook
