#include "runtime/panel.h"

#include <algorithm>
#include <cmath>

namespace meadow::view {

PanelValues panel_values(const ViewState& s, const Environment& env, const MotionSettings& m) {
  PanelValues v;
  v.night = env.night;
  v.weather = weather(s);
  v.fog = s.fog;
  v.fog_density = s.fog_density;
  v.sun_angle_degrees = std::remainder(s.sun_angle_degrees, 360.0f);
  v.lamps = s.point_lights;
  v.mode = s.mode;
  v.move_speed = m.move_speed;
  v.overlay = s.overlay;
  return v;
}

void apply_panel(const PanelValues& edited, ViewState& s, Environment& env, MotionSettings& m) {
  const PanelValues now = panel_values(s, env, m);
  if (edited.night != now.night) {
    const float night = std::clamp(edited.night, 0.0f, 1.0f);
    s.night_level = night;
    s.night = night >= 0.5f;  // what N does next: back to day from the evening on
    env.night = night;
  }
  if (edited.weather != now.weather) set_weather(s, edited.weather);
  s.fog = edited.fog;
  if (edited.fog_density != now.fog_density) set_fog_density(s, std::clamp(edited.fog_density, 0.0f, kMaxFogDensity));
  if (edited.sun_angle_degrees != now.sun_angle_degrees)
    s.sun_angle_degrees = std::clamp(edited.sun_angle_degrees, -180.0f, 180.0f);
  s.point_lights = edited.lamps;
  s.mode = edited.mode;
  if (edited.move_speed != now.move_speed) m.move_speed = std::clamp(edited.move_speed, kSlowestMove, kFastestMove);
  s.overlay = edited.overlay;
}

void FrameTimes::add(float ms) {
  ms_[next_] = ms;
  next_ = (next_ + 1) % kFrames;
  count_ = std::min(count_ + 1, kFrames);
}

float FrameTimes::latest() const { return count_ == 0 ? 0.0f : ms_[(next_ + kFrames - 1) % kFrames]; }

float FrameTimes::mean() const {
  float sum = 0;
  for (size_t i = 0; i < count_; ++i) sum += ms_[i];
  return count_ == 0 ? 0.0f : sum / float(count_);
}

float FrameTimes::max() const { return count_ == 0 ? 0.0f : *std::max_element(ms_.begin(), ms_.begin() + long(count_)); }

}  // namespace meadow::view
