// What the window's panel shows and changes, as plain data: the panel draws these values and
// hands back what its widgets made of them; apply_panel() turns each change into the state
// change the keys make (the same setters press_key() uses), so the panel can do nothing the
// keys cannot and a test checks it without a window. The frame-time plot's ring is here too.
#pragma once

#include <array>
#include <cstddef>

#include "runtime/frame_state.h"
#include "runtime/runtime.h"

namespace meadow::view {

struct PanelValues {
  float night = 0;  // the time of day now: 0 full day .. 1 full night (N's 5 s change moves it)
  Weather weather = Weather::Clear;
  bool fog = false;
  float fog_density = 0;
  float sun_angle_degrees = 0;  // as 5 and 6 turn it, in -180..180
  bool lamps = true;
  RenderMode mode = RenderMode::Solid;
  float move_speed = 6.0f;  // metres per second
  bool overlay = false;
};

// The camera speeds the panel offers, m/s.
inline constexpr float kSlowestMove = 0.5f, kFastestMove = 60.0f;

PanelValues panel_values(const ViewState& state, const Environment& env, const MotionSettings& motion);

// Makes the state what `edited` says where it differs from panel_values() of it. The time of
// day goes there at once (dragging the slider is the change) and stays; N then goes from there
// all the way. Values outside the panel's ranges are held to them.
void apply_panel(const PanelValues& edited, ViewState& state, Environment& env, MotionSettings& motion);

// The last frames' times, for the plot: a ring, oldest first from offset().
class FrameTimes {
 public:
  static constexpr size_t kFrames = 120;
  void add(float ms);
  size_t count() const { return count_; }
  const float* values() const { return ms_.data(); }
  // Where the oldest of a full ring is (0 until it is full).
  size_t offset() const { return count_ < kFrames ? 0 : next_; }
  float latest() const;  // 0: none yet
  float mean() const;    // 0: none yet
  float max() const;     // 0: none yet

 private:
  std::array<float, kFrames> ms_{};
  size_t next_ = 0, count_ = 0;
};

}  // namespace meadow::view
