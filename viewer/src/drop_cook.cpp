#include "drop_cook.h"

#include <cstdio>
#include <thread>

namespace meadow::view {

namespace fs = std::filesystem;

bool cook_source(const OpenTarget& t) {
  std::error_code ec;
  fs::create_directories(t.packs, ec);
  const CookRun r = run_cooker(find_cooker(), t.path, t.packs);
  if (!r.output.empty()) std::fputs(r.output.c_str(), stderr);
  if (r.exit_code != 0) {
    std::fprintf(stderr, "meadow-view: error: cannot cook %s (%s)\n", t.path.c_str(),
                 r.exit_code < 0 ? "meadow-cook did not start" : ("meadow-cook exit " + std::to_string(r.exit_code)).c_str());
    return false;
  }
  return true;
}

std::optional<fs::path> cooked_scene(const fs::path& scene, const fs::path& cache_root) {
  if (auto target = open_target(scene, cache_root); target && target->cook) {
    if (!cook_source(*target)) return std::nullopt;
    return target->packs;
  }
  return scene;
}

std::optional<fs::path> DropAndCook::update(const std::vector<std::string>& dropped) {
  std::optional<fs::path> open;
  if (auto target = dropped_target(dropped, cache_root_)) {
    if (!target->cook) {
      open = target->packs;
    } else if (!cook_) {
      std::fprintf(stderr, "meadow-view: cooking %s\n", target->path.c_str());
      cook_ = std::make_shared<Cook>();
      cook_->target = *target;
      std::thread([job = cook_] {
        job->ok = cook_source(job->target);
        job->done.store(true, std::memory_order_release);
      }).detach();
    } else {
      tell("still cooking " + cook_->target.path.filename().string() + "; drop again when it is open",
           std::chrono::seconds(4));
    }
  }
  if (cook_ && cook_->done.load(std::memory_order_acquire)) {
    if (cook_->ok) {
      open = cook_->target.packs;
    } else {
      tell("cannot cook " + cook_->target.path.filename().string() + " (see the terminal); kept the scene",
           std::chrono::seconds(6));
    }
    cook_.reset();
  }
  return open;
}

std::string DropAndCook::notice() const { return Clock::now() < notice_until_ ? notice_ : std::string(); }

void DropAndCook::tell(std::string notice, std::chrono::seconds how_long) {
  notice_ = std::move(notice);
  notice_until_ = Clock::now() + how_long;
}

}  // namespace meadow::view
