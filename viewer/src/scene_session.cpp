#include "scene_session.h"

#include <glad/gl.h>

#include <algorithm>
#include <cstdio>

namespace meadow::view {

namespace fs = std::filesystem;

ScenePacks::ScenePacks(const fs::path& scene_file) : dir_(scene_file.parent_path()) {
  request(scene_file.filename().string());
}

void ScenePacks::poll(Renderer& renderer, const std::function<void(const pack::Pack&)>& on_scene, size_t max_packs) {
  for (size_t handed = 0; handed < max_packs;) {
    auto r = loader_.poll();
    if (!r) break;
    const std::string name = r->path.filename().string();
    std::erase(pending_, name);  // so that a corrected pack is requested again
    if (!r->pack) {
      if (hashes_.count(name)) {
        // A pack that went bad under us (cut short, or being copied over): the renderer keeps
        // the whole one it has, and the loader reads the file again when it changes.
        std::fprintf(stderr, "%s: error: %s; keeping the pack loaded before until the file is whole again\n",
                     r->path.c_str(), r->error.c_str());
      } else {
        std::fprintf(stderr, "%s: error: %s\n", r->path.c_str(), r->error.c_str());
        failed_ = true;
      }
      std::fflush(stderr);
      continue;
    }
    const uint64_t hash = r->pack->pack.header().content_hash;
    auto known = hashes_.find(name);
    if (known != hashes_.end() && known->second == hash) continue;  // e.g. asked for twice
    if (known != hashes_.end()) reloaded_.push_back(name);
    hashes_[name] = hash;
    const pack::Pack& p = r->pack->pack;
    if (p.kind() == pack::PackKind::Scene) {
      have_scene_ = true;
      on_scene(p);
      request_named(p);
    }
    renderer.set_pack(name, std::move(r->pack));
    ++handed;
  }
}

bool ScenePacks::first_time_whole() {
  if (announced_ || !settled()) return false;
  announced_ = true;
  return true;
}

void ScenePacks::request(const std::string& name) {
  if (std::find(pending_.begin(), pending_.end(), name) != pending_.end()) return;
  pending_.push_back(name);
  loader_.request(dir_ / name);
}

void ScenePacks::request_named(const pack::Pack& scene) {
  for (const pack::PackRef& ref : scene.table<pack::PackRef>()) {
    const std::string file(scene.string(ref.file));
    auto it = hashes_.find(file);
    if (it == hashes_.end() || it->second != ref.content_hash) request(file);
  }
}

namespace {
fs::path scene_file_of(const fs::path& scene) {
  return scene.extension() == ".mpk" ? scene : scene / pack::pack_file_name(pack::PackKind::Scene);
}
}  // namespace

SceneSession::SceneSession(const fs::path& scene)
    : scene_file_(scene_file_of(scene)), packs_(std::make_unique<ScenePacks>(scene_file_)) {}

bool SceneSession::open_pending(Renderer& renderer) {
  if (!next_) return false;
  renderer.clear_packs();
  scene_file_ = scene_file_of(*next_);
  next_.reset();
  packs_ = std::make_unique<ScenePacks>(scene_file_);
  std::printf("meadow-view: opened %s\n", scene_file_.c_str());
  std::fflush(stdout);
  return true;
}

void SceneSession::report_shown(const Renderer& renderer) {
  if (!renderer.uploads_pending() && packs_->first_time_whole()) {
    std::printf("meadow-view: loaded %s\n", scene_file_.parent_path().c_str());  // a finished frame shows it all
    std::fflush(stdout);
  }
  if (auto reloaded = renderer.uploads_pending() ? std::vector<std::string>{} : packs_->take_reloaded(); !reloaded.empty()) {
    glFinish();  // "reloaded" once a finished frame shows it (a test, or a person, may time it)
    for (const std::string& name : reloaded) std::printf("meadow-view: reloaded %s\n", name.c_str());
    std::fflush(stdout);
  }
}

}  // namespace meadow::view
