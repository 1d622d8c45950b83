// The viewer application: settings from the command line, and the frame loop that ties the
// platform, the loader, the runtime scene and the renderer together.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "runtime/runtime.h"

namespace meadow::view {

struct ViewerSettings {
  std::filesystem::path scene = "build_assets/countryside";  // a folder or its scene.mpk
  bool headless = false;
  int width = 1280, height = 720;
  std::optional<int> frames;  // stop after N frames (headless default: 1)
  std::filesystem::path screenshot;
  std::filesystem::path capture_dir;
  std::filesystem::path stats;
  std::optional<std::pair<glm::vec3, glm::vec3>> camera;  // position, target
  std::vector<std::pair<glm::vec3, glm::vec3>> views;     // counted frame i's camera (--views)
  float start_time = 0;
  std::optional<float> fixed_dt;  // headless default: 1/60
  uint32_t seed = 1;
  std::vector<Key> presses;  // one per frame from the first
  std::vector<Key> held;     // held down through every frame (W, arrows...: the moving keys)
  bool vsync = true;
  int msaa = 0;  // samples per pixel; 0: auto (4 on a GPU, 1 on a software renderer)
  int shadow_size = -1;  // texels per cascade side; -1: auto (2048 on a GPU, 1024 software); 0: off
  bool reflections = true;  // the lake's mirror (passes/reflection.h)
  bool lamp_shadows = true;  // the lamps' shadows (passes/lamp_shadows.h)
  bool smoke = true;        // smoke and fire (passes/smoke.h)
  bool thinning = true;     // dense forests thin out with distance (runtime/thinning.h)
  float wind = 1.0f;        // the scene's wind times this: 0 calm (trees at rest, the lake's waves least)
};

// Parses argv into settings. Returns false with a message on a usage error; sets `exit_now`
// for --help and --version (whose text goes to `message`).
bool parse_arguments(int argc, char** argv, ViewerSettings& out, std::string& message, bool& exit_now);

// Runs the viewer; returns the process exit code (0 ok, 1 a pack could not be used headless or
// a GL error, 2 usage, 3 no OpenGL context).
int run_viewer(const ViewerSettings& settings);

}  // namespace meadow::view
