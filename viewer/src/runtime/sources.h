// Opening sources as f3d users expect (`meadow-view model.glb`, or a file dropped on the
// window): the viewer never parses a source itself; it runs meadow-cook into a cache folder of
// its own for that source and opens the packs there. An unchanged source is up to date in its
// folder, so a second open cooks nothing. No GL here: tests drive it as plain functions.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace meadow::view {

// A source the cooker reads: .obj, .gltf, .glb, or a scene description (.json).
bool is_source(const std::filesystem::path& p);

// What a path given to the viewer opens: a folder of packs, a scene.mpk, or a source (cooked
// first). Empty when it is none of these.
struct OpenTarget {
  std::filesystem::path path;  // as given
  bool cook = false;           // a source: cook it into `packs` first
  std::filesystem::path packs; // the folder (or scene.mpk) to open
};
std::optional<OpenTarget> open_target(const std::filesystem::path& p, const std::filesystem::path& cache_root);

// The drop handler: the first dropped path that the viewer can open, if any.
std::optional<OpenTarget> dropped_target(const std::vector<std::string>& paths, const std::filesystem::path& cache_root);

// $XDG_CACHE_HOME/meadow, else $HOME/.cache/meadow, else a folder under the temp directory.
std::filesystem::path default_cache_root();

// The folder of cooked packs for one source: named after it, and a hash of its absolute path
// so that two sources of the same name do not share one.
std::filesystem::path cache_folder(const std::filesystem::path& source, const std::filesystem::path& cache_root);

// meadow-cook beside the running program (as the build and an install put them), else the one
// on PATH.
std::filesystem::path find_cooker();

// One run of meadow-cook. `output` holds what it printed (its messages name the file and
// line); `cooked` is false when every pack was up to date.
struct CookRun {
  int exit_code = -1;  // -1: it could not be started
  std::string output;
  bool cooked = false;
};
CookRun run_cooker(const std::filesystem::path& cooker, const std::filesystem::path& source,
                   const std::filesystem::path& out_dir);

}  // namespace meadow::view
