// Sources opened by cooking them first: the one the command line names (cooked before the
// viewer starts), and a file dropped on the window (cooked on a thread of its own while the
// scene stays live, then opened). Cooking runs meadow-cook into the viewer's cache folder.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/sources.h"

namespace meadow::view {

// Runs meadow-cook on a source into its cache folder, passing on what the cooker printed
// (its messages name the file and line). False when the cook failed (said on stderr).
bool cook_source(const OpenTarget& target);

// What to open for the command line's scene: the scene itself, or when it is a source (a model,
// or a scene description), the packs it was just cooked into. None when the cook failed.
std::optional<std::filesystem::path> cooked_scene(const std::filesystem::path& scene,
                                                  const std::filesystem::path& cache_root);

// Files dropped on the window: packs open at once; a source is cooked first, one at a time.
// The cook's thread is detached, so closing the viewer never waits for a cook.
class DropAndCook {
 public:
  explicit DropAndCook(std::filesystem::path cache_root) : cache_root_(std::move(cache_root)) {}

  // Takes the paths dropped since the last frame, and sees whether the cook under way has
  // finished. Returns the scene to open, if one is ready.
  std::optional<std::filesystem::path> update(const std::vector<std::string>& dropped);
  // A line for the overlay for a few seconds (a cook's failure, a drop while cooking); empty
  // when there is none to show.
  std::string notice() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Cook {
    OpenTarget target;
    std::atomic<bool> done{false};
    bool ok = false;
  };
  void tell(std::string notice, std::chrono::seconds how_long);

  std::filesystem::path cache_root_;
  std::shared_ptr<Cook> cook_;  // the cook under way; null: none
  std::string notice_;
  Clock::time_point notice_until_{};
};

}  // namespace meadow::view
