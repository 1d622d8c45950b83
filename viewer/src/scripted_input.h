// What the command line plays instead of a person: --press's keys (one a counted frame from the
// first), --hold's keys (down through every counted frame), --views' cameras (counted frame i's),
// the fixed time step and how many frames to count. No GL, no window.
#pragma once

#include <algorithm>
#include <glm/glm.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "runtime/runtime.h"
#include "viewer.h"

namespace meadow::view {

class ScriptedInput {
 public:
  explicit ScriptedInput(const ViewerSettings& settings);

  // A frame's time step: the fixed one (--fixed-dt, headless 1/60 s by default), else the real
  // time since the last frame, at most 0.1 s (so that a stall does not throw the camera).
  float step(float real_dt) const { return use_fixed_dt_ ? fixed_step_ : std::min(real_dt, 0.1f); }
  // The counted frames to draw before the run ends (--frames; --views: one a view; headless: 1);
  // 0: until the viewer is closed.
  int frame_limit() const { return frame_limit_; }
  // Whether counted frame `counted` (from 0) is the last the run draws.
  bool last_frame(int counted) const { return frame_limit_ > 0 && counted + 1 == frame_limit_; }
  // Whether the run has counted all its frames.
  bool done(int counted) const { return frame_limit_ > 0 && counted >= frame_limit_; }

  // The key pressed in the next counted frame, if any is left (each is given once).
  std::optional<Key> next_press();
  // Holds the --hold keys down in `input`.
  void hold(InputState& input) const;
  // Counted frame `counted`'s camera (position, target) from --views, if it has one.
  const std::pair<glm::vec3, glm::vec3>* view(int counted) const;

 private:
  std::vector<Key> presses_, held_;
  std::vector<std::pair<glm::vec3, glm::vec3>> views_;
  size_t next_press_ = 0;
  bool use_fixed_dt_ = false;
  float fixed_step_ = 1.0f / 60.0f;
  int frame_limit_ = 0;
};

}  // namespace meadow::view
