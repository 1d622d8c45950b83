// The figures of a run's counted frames: kept for the overlay and written as the --stats JSON.
// No GL: what the JSON says of the renderer and the camera is handed in (StatsContext).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "frame_stats.h"

namespace meadow::view {

// The value at fraction `p` (0: the least, 0.5: the median, 1: the most) of `v`, the nearest
// rank; 0 for no values.
double percentile(std::vector<double> v, double p);

// What the stats say besides the frames' figures: the renderer, the process, the camera.
struct StatsContext {
  std::string renderer;  // GL_RENDERER
  int width = 0, height = 0, samples = 1;
  uint64_t bytes_uploaded = 0;
  uint64_t peak_rss_bytes = 0;
  glm::vec3 camera_position{0.0f}, camera_target{0.0f};  // where the camera ended
};

// Figures of the counted frames, for --stats and the overlay.
struct StatsLog {
  std::vector<double> cpu_ms;
  std::vector<std::string> pass_names;  // every pass that ran in a counted frame, first seen first
  std::map<std::string, std::vector<double>> pass_gpu_ms, pass_cpu_ms, pass_fragments;
  uint64_t max_draws = 0, max_tris = 0, max_frags = 0, max_shaded = 0;
  FrameStats last;
  bool keep_frames = false;  // per_frame: only for --stats (a window counts every frame)
  nlohmann::ordered_json per_frame = nlohmann::ordered_json::array();  // each counted frame's figures
  double first_frame_ms = -1, loaded_ms = -1;
  uint64_t drawn = 0;  // every frame rendered, counted or not (a window draws while loading)
  nlohmann::ordered_json storm;  // the storm's flashes and thunder (thunder.h); null: none

  // A counted frame: its CPU time and the renderer's figures of it.
  void record(double frame_cpu_ms, const FrameStats& s);
  // The --stats document, its fields in the order the file has them.
  nlohmann::ordered_json json(const StatsContext& context) const;
};

}  // namespace meadow::view
