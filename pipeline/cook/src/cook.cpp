// The cook driver (cook.h): plan the packs, skip what is up to date, build the rest, write.
//
// The packs themselves are built by the builders of builder.h, one per kind, each declared
// with the part of the input its key covers; this file knows no pack's contents.
#include "meadow/cook/cook.h"

#include <algorithm>
#include <set>

#include "builder.h"
#include "cache.h"
#include "meadow/cook/file_io.h"
#include "meadow/cook/texture_cache.h"
#include "meadow/version.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace meadow::cook {

// The suffix changes with what the cooker makes of the same input (cook4: far forms, world-grid
// tiles that coarsen with distance; cook5: an OBJ's open surfaces double-sided; cook6: triangles
// in a canonical order before optimizing), so caches from before are not trusted.
const char* cooker_version() { return MEADOW_VERSION "+cook6"; }

bool is_scene_description(const fs::path& input) { return lower_extension(input) == ".json"; }

namespace {

// The geometry packs a cook may make, in the order they are built and reported; the scene
// pack, which names them, comes after.
const PackBuilderSpec* const kGeometryPacks[] = {&kModelPack, &kStaticPack, &kTreesPack, &kBalloonPack};

// A geometry pack of this cook: what builds it, its key, and what building it made.
struct Job {
  const PackBuilderSpec* spec;
  std::string file, key;
  bool skip = false;  // the cache has it, current
  Built built;
};

class Cook {
 public:
  Cook(const CookSettings& st, const PackCallback& on_pack)
      : st_(st), on_pack_(on_pack), t0_(Clock::now()), started_ns_(files_clock_now_ns()),
        model_(!is_scene_description(st.input)),
        input_id_(fs::absolute(st.input).lexically_normal().string()) {}

  CookResult run() {
    remove_stale_temporaries();
    loaded_ = st_.force ? Cache{} : load_cache(st_.out_dir);
    if (nothing_to_do()) return done(CookResult::Status::Ok);
    if (model_ && !st_.only.empty()) {
      result_.diags.error(st_.input.string(), 0, "--only cooks one pack of a scene description, not of a model");
      return done(CookResult::Status::BadInput);
    }
    // The description's stamp, taken before it is parsed: should it change in between, the
    // stamp is of the older bytes and the next cook parses it again.
    const std::vector<InputStamp> description = model_ ? std::vector<InputStamp>{} : hash_inputs({st_.input});
    if (!model_ && !parse_scene(st_.input, scene_, result_.diags)) return done(CookResult::Status::BadInput);
    if (!make_output_folder()) return done(CookResult::Status::OutputError);
    cache_ = std::move(loaded_.packs);  // with any stamps the check above refreshed
    next_.input = input_id_;
    next_.settings = settings_key(st_);
    // Only a cook of every pack vouches for the whole description: after a cook of one pack
    // (--only) the others' keys are unchecked, so the next whole cook parses and checks them.
    if (st_.only.empty()) next_.description = description;
    plan();
    if (!st_.only.empty() && !keep_only()) return done(CookResult::Status::BadInput);
    if (!build_geometry()) return done(CookResult::Status::BadInput);
    if (scene_step_ && !scene_pack()) return done(CookResult::Status::BadInput);
    finish_inputs();
    if (!write_packs()) return done(CookResult::Status::OutputError);
    save_cache();
    report();
    return done(CookResult::Status::Ok);
  }

 private:
  CookResult done(CookResult::Status s) {
    result_.status = s;
    result_.seconds = since(t0_);
    return std::move(result_);
  }

  // What a killed cook left behind (its temporary packs, up to the size of a pack each, and
  // texture cache entries); those of a cook running now into the same folder stay.
  void remove_stale_temporaries() {
    std::error_code ec;
    result_.stale_temporaries_removed = pack::remove_stale_temporaries(st_.out_dir);
    for (fs::directory_iterator it(texture_cache_root(st_.out_dir), ec), end; !ec && it != end; it.increment(ec))
      if (it->is_directory()) result_.stale_temporaries_removed += pack::remove_stale_temporaries(it->path());
  }

  // Nothing to do? When the cache is of this input with these settings, the description is
  // unchanged (and with it every key) and every pack it records is current, the cook is over
  // before the description is parsed.
  bool nothing_to_do() {
    const std::string scene_file = pack::pack_file_name(pack::PackKind::Scene);
    if (!st_.only.empty() || loaded_.packs.empty() || !loaded_.packs.count(scene_file) || loaded_.input != input_id_ ||
        loaded_.settings != settings_key(st_) || (!model_ && loaded_.description.empty()))
      return false;
    bool restamped = false;
    bool current = inputs_unchanged(loaded_.description, &restamped);
    for (auto& [name, e] : loaded_.packs) current = current && up_to_date(e, e.key, st_.out_dir / name, &restamped);
    if (!current) return false;
    for (const PackBuilderSpec* spec : kGeometryPacks) report_current(pack::pack_file_name(spec->kind));
    report_current(scene_file);
    finish_inputs();
    std::set<std::string> all;
    for (const auto& [name, e] : loaded_.packs) all.insert(name);
    if (restamped) write_cache(loaded_, all);
    if (on_pack_)
      for (const PackReport& r : result_.packs) on_pack_(r);
    return true;
  }

  void report_current(const std::string& file) {
    if (auto it = loaded_.packs.find(file); it != loaded_.packs.end())
      result_.packs.push_back(current_report(file, it->second, st_.out_dir, result_.inputs));
  }

  bool make_output_folder() {
    std::error_code ec;
    fs::create_directories(st_.out_dir, ec);
    if (ec || !fs::is_directory(st_.out_dir, ec)) {
      result_.diags.error(st_.out_dir.string(), 0, "cannot create output folder: " + ec.message());
      return false;
    }
    return true;
  }

  const SceneDesc* scene() const { return model_ ? nullptr : &scene_; }

  // Every geometry pack the input has, keyed on what its builder reads.
  void plan() {
    for (const PackBuilderSpec* spec : kGeometryPacks)
      if (spec->present(scene()))
        jobs_.push_back({spec, pack::pack_file_name(spec->kind),
                         pack_key(spec->kind, spec->key_inputs(scene(), st_), st_), false, {}});
  }

  // --only: one pack. A geometry pack is cooked alone; the scene pack takes the others'
  // content hashes from their files, which must be there already (a build system orders the
  // steps: scene.mpk's depends on the others').
  bool keep_only() {
    scene_step_ = st_.only == "scene";
    std::vector<Job> kept;
    for (Job& j : jobs_) {
      if (j.file == st_.only + ".mpk") kept.push_back(std::move(j));
      else if (scene_step_) read_on_disk(j);
    }
    if (result_.diags.has_errors()) return false;
    if (kept.empty() && !scene_step_) {
      result_.diags.error(st_.input.string(), 0,
                          "the scene has no " + st_.only + " group: nothing to cook for --only " + st_.only);
      return false;
    }
    jobs_ = std::move(kept);
    return true;
  }

  // For the scene pack's step alone: a geometry pack's content hash, from its file.
  void read_on_disk(const Job& j) {
    const fs::path path = st_.out_dir / j.file;
    pack::FileHeader h;
    if (!whole_pack_header(path, h)) {
      result_.diags.error(path.string(), 0,
                          "not cooked yet (or not whole): scene.mpk records its content hash; cook it first with --only " +
                              std::string(pack::pack_kind_name(uint16_t(j.spec->kind))));
      return;
    }
    PackReport r;
    r.file = j.file;
    r.content_hash = h.content_hash;
    r.bytes = h.file_size;
    on_disk_.push_back(r);
  }

  // Builds every geometry pack the cache does not have; false when one cannot be built.
  bool build_geometry() {
    for (Job& j : jobs_)
      if (auto it = cache_.find(j.file); it != cache_.end())
        j.skip = up_to_date(it->second, j.key, st_.out_dir / j.file);
    // Packs in parallel; each pack also spreads its own work over the jobs.
    parallel_for(jobs_.size(), std::max(1u, std::min<unsigned>(st_.jobs, unsigned(jobs_.size()))), [&](size_t i) {
      if (!jobs_[i].skip) jobs_[i].built = jobs_[i].spec->build(scene(), st_);
    });
    bool ok = true;
    for (Job& j : jobs_) {
      if (j.skip) {
        next_.packs[j.file] = cache_[j.file];
        geometry_reports_.push_back(current_report(j.file, cache_[j.file], st_.out_dir, result_.inputs));
        continue;
      }
      result_.diags.append(j.built.diags);
      ok &= j.built.ok && !j.built.diags.has_errors();
      j.built.report.cooked = true;
      geometry_reports_.push_back(j.built.report);
      result_.inputs.insert(result_.inputs.end(), j.built.inputs.begin(), j.built.inputs.end());
    }
    return ok;
  }

  // The scene pack names the others by content hash, so it is keyed on them too. False when
  // it cannot be built.
  bool scene_pack() {
    const std::string file = pack::pack_file_name(pack::PackKind::Scene);
    const std::vector<PackReport>& named = st_.only == "scene" ? on_disk_ : geometry_reports_;
    scene_key_ = pack_key(pack::PackKind::Scene, scene_pack_key_inputs(scene(), named), st_);
    if (auto it = cache_.find(file); it != cache_.end())
      scene_skip_ = up_to_date(it->second, scene_key_, st_.out_dir / file);
    if (scene_skip_) {
      scene_built_.report = current_report(file, cache_[file], st_.out_dir, result_.inputs);
      next_.packs[file] = cache_[file];
      return true;
    }
    if (model_) frame_model();
    scene_built_ = build_scene_pack(scene_, named, st_);
    result_.diags.append(scene_built_.diags);
    if (!scene_built_.ok || scene_built_.diags.has_errors()) return false;
    scene_built_.report.cooked = true;
    result_.inputs.insert(result_.inputs.end(), scene_built_.inputs.begin(), scene_built_.inputs.end());
    return true;
  }

  // A model's scene frames the model: its bounds from the pack just built, or from the one on
  // disk whose content hash the cache just matched.
  void frame_model() {
    Built& model = jobs_[0].built;
    if (jobs_[0].skip) {
      pack::ReadOptions hashed;
      hashed.verify_checksums = false;
      if (auto p = pack::Pack::open(st_.out_dir / jobs_[0].file, hashed); p.ok())
        mesh_bounds(*p, model.bounds_lo, model.bounds_hi);
    }
    scene_ = scene_for_model(model.bounds_lo, model.bounds_hi);
    scene_.file = st_.input;
  }

  // Every input of the cook, once each, in order (the depfile's list).
  void finish_inputs() {
    if (!model_) result_.inputs.push_back(st_.input);
    std::sort(result_.inputs.begin(), result_.inputs.end());
    result_.inputs.erase(std::unique(result_.inputs.begin(), result_.inputs.end()), result_.inputs.end());
  }

  // Everything is built and valid: write, each pack atomically, the scene pack last so that a
  // viewer never sees a scene naming packs that are not there yet.
  bool write_packs() {
    for (Job& j : jobs_)
      if (!j.skip && !write_one(j.built, j.key)) return false;
    return !scene_step_ || scene_skip_ || write_one(scene_built_, scene_key_);
  }

  // A pack whose bytes are already on disk is left as it is: same file, same identity.
  bool write_one(Built& b, const std::string& key) {
    const fs::path path = st_.out_dir / b.report.file;
    b.report.rewritten = !holds(path, b.bytes);
    if (b.report.rewritten)
      if (pack::Status s = pack::write_file_atomic(path, b.bytes, {.sync = st_.sync}); !s) {
        result_.diags.error(path.string(), 0, s.error().message);
        return false;
      }
    next_.packs[b.report.file] = CacheEntry{key, hex(b.report.content_hash), hash_inputs(b.inputs, started_ns_)};
    return true;
  }

  // The cache entries this cook decides: its packs', and those of groups the scene no longer has.
  void save_cache() {
    std::set<std::string> owns;
    for (const Job& j : jobs_) owns.insert(j.file);
    if (scene_step_) owns.insert(pack::pack_file_name(pack::PackKind::Scene));
    for (const PackBuilderSpec* spec : kGeometryPacks) {
      const std::string file = pack::pack_file_name(spec->kind);
      const bool on_disk =
          std::any_of(on_disk_.begin(), on_disk_.end(), [&](const PackReport& r) { return r.file == file; });
      if (st_.only.empty() || (st_.only == "scene" && spec != &kModelPack && !on_disk)) owns.insert(file);
    }
    write_cache(next_, owns);
  }

  void write_cache(const Cache& cache, const std::set<std::string>& owns) {
    if (pack::Status s = update_cache(st_.out_dir, cache, owns, st_.sync); !s)
      result_.diags.warn((st_.out_dir / kCacheFile).string(), 0, "cannot write the cook cache: " + s.error().message);
  }

  void report() {
    for (size_t i = 0; i < jobs_.size(); ++i)
      if (!jobs_[i].skip) geometry_reports_[i].rewritten = jobs_[i].built.report.rewritten;
    for (const PackReport& r : geometry_reports_) result_.packs.push_back(r);
    if (scene_step_) result_.packs.push_back(scene_built_.report);
    if (on_pack_)
      for (const PackReport& r : result_.packs) on_pack_(r);
  }

  const CookSettings& st_;
  const PackCallback& on_pack_;
  const Clock::time_point t0_;
  // When the cook began, on the clock files' times are read from: an input written since may
  // not be what the cook read (hash_inputs).
  const int64_t started_ns_;
  const bool model_;  // a single model, not a scene description
  const std::string input_id_;
  CookResult result_;
  Cache loaded_;  // the cache as this cook found it
  SceneDesc scene_;
  std::map<std::string, CacheEntry> cache_;  // loaded_'s packs, once checked
  Cache next_;  // what this cook leaves
  std::vector<Job> jobs_;
  std::vector<PackReport> on_disk_;  // --only scene: the geometry packs' files
  std::vector<PackReport> geometry_reports_;
  bool scene_step_ = true;  // this cook makes the scene pack
  bool scene_skip_ = false;
  std::string scene_key_;
  Built scene_built_;
};

}  // namespace

CookResult cook(const CookSettings& st, const PackCallback& on_pack) { return Cook(st, on_pack).run(); }

}  // namespace meadow::cook
