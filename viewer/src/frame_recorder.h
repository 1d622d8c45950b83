// What a run leaves behind: each counted frame's picture (--capture-dir), the last one
// (--screenshot), and the figures of them all (--stats; the overlay shows the last frame's).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "renderer.h"
#include "runtime/runtime.h"
#include "stats_log.h"
#include "viewer.h"

namespace meadow::view {

class FrameRecorder {
 public:
  using Clock = std::chrono::steady_clock;
  // `start`: when the viewer started, which the load times count from.
  FrameRecorder(const ViewerSettings& settings, Clock::time_point start);

  // A frame was drawn (counted or not): `scene_shown`, it had a scene pack to show (the first
  // such is the time to the first frame); `loaded`, every pack of the scene was in.
  void drawn(bool scene_shown, bool loaded);
  // A counted frame, which began at `frame_start`: its picture written to the capture folder,
  // or kept for the screenshot when it is the `last` frame of the run; then its figures. False,
  // said on stderr, when its picture could not be written.
  bool record(const Renderer& renderer, bool last, Clock::time_point frame_start);
  // Once the frame loop has ended: the screenshot (the last counted frame, else the last frame
  // drawn) and the stats. False, said on stderr, when one could not be written.
  bool write_outputs(const Renderer& renderer, const Camera& camera);

  int counted() const { return counted_; }
  uint64_t frames_drawn() const { return log_.drawn; }
  // Nothing is drawn yet: a scene pack that arrives now sets how the run starts.
  bool before_first_frame() const { return counted_ == 0 && log_.first_frame_ms < 0; }
  // The last counted frame's CPU time (0: none yet) and figures, for the overlay.
  double last_cpu_ms() const { return log_.cpu_ms.empty() ? 0.0 : log_.cpu_ms.back(); }
  const FrameStats& last() const { return log_.last; }
  // The storm's flashes and thunder, for --stats (once the frame loop has ended).
  void set_storm(const nlohmann::ordered_json& events) { log_.storm = events; }

 private:
  double ms_since(Clock::time_point t) const;

  std::filesystem::path capture_dir_, screenshot_, stats_;
  Clock::time_point start_;
  StatsLog log_;
  int counted_ = 0;
  std::vector<uint8_t> pixels_;  // the screenshot's, once read
};

}  // namespace meadow::view
