// The open scene's packs: requested, loaded on the loader's thread, handed to the renderer,
// watched on disk and loaded again when the cooker replaces them; and another scene opened in
// their place (a dropped folder).
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "loader.h"
#include "renderer.h"

namespace meadow::view {

// The packs of one scene. A scene pack pulls in the packs it names; a pack the cooker replaces
// is loaded again (the cooker replaces packs atomically, so a changed file is a whole new
// pack). Watching and loading run on the loader's thread, so a replaced pack is read while the
// render thread is still drawing a frame.
class ScenePacks {
 public:
  explicit ScenePacks(const std::filesystem::path& scene_file);

  // Hands finished loads to the renderer, at most `max_packs` of them, calling `on_scene`
  // first for a scene pack. A pack that could not be loaded is reported and not retried until
  // its file changes (one that loaded before stays as it was); one whose content is what the
  // renderer already has is dropped.
  void poll(Renderer& renderer, const std::function<void(const pack::Pack&)>& on_scene,
            size_t max_packs = std::numeric_limits<size_t>::max());

  // The packs loaded again since the last call: the caller says so once a frame has shown them
  // whole (their uploads done).
  std::vector<std::string> take_reloaded() { return std::exchange(reloaded_, {}); }

  // True once, on the first call after the scene and every pack it names are in.
  bool first_time_whole();

  bool have_scene() const { return have_scene_; }
  // A pack could not be loaded and there is no earlier version of it to show.
  bool failed() const { return failed_; }
  bool busy() const { return loader_.busy(); }
  // Blocks until a requested pack has been read (or `timeout` has passed).
  void wait(std::chrono::milliseconds timeout) const { loader_.wait(timeout); }
  // The scene and every pack it names have arrived (their textures may still be uploading).
  bool settled() const { return have_scene_ && pending_.empty() && !loader_.busy(); }

 private:
  void request(const std::string& name);  // queues a pack of the scene's folder once
  // A scene pack has arrived: every pack it names that is missing or differs from what is loaded.
  void request_named(const pack::Pack& scene);

  std::filesystem::path dir_;
  Loader loader_;
  std::map<std::string, uint64_t> hashes_;   // loaded pack file -> content hash
  std::vector<std::string> pending_;         // requested, not arrived yet
  std::vector<std::string> reloaded_;
  bool have_scene_ = false, failed_ = false, announced_ = false;
};

// The scene the viewer shows, and the one to show next.
class SceneSession {
 public:
  // `scene`: a folder of packs or its scene.mpk.
  explicit SceneSession(const std::filesystem::path& scene);

  const std::filesystem::path& scene_file() const { return scene_file_; }
  ScenePacks& packs() { return *packs_; }

  // Asks for another scene (a folder, or its scene.mpk), opened between frames.
  void open_next(std::filesystem::path scene) { next_ = std::move(scene); }
  // Opens the scene open_next() asked for, if any: the renderer lets go of this scene's packs
  // and the new scene's are requested. Between frames, so that no reference to the old
  // scene's packs is live. True when another scene was opened.
  bool open_pending(Renderer& renderer);
  // Once a frame is presented: says "loaded" when it first showed the whole scene, and
  // "reloaded" for each pack loaded again once a finished frame shows it.
  void report_shown(const Renderer& renderer);

 private:
  std::filesystem::path scene_file_;
  std::unique_ptr<ScenePacks> packs_;
  std::optional<std::filesystem::path> next_;
};

}  // namespace meadow::view
