// What a frame is seen through: the camera, the toggles, the weather and time of day, the tour,
// and what the open scene sets of them (its settings, look, bounds and ground). The scene's
// packs set them up; keys and held keys change them. No GL: the platform is told only of the
// mouse's capture.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>

#include "meadow/pack/reader.h"
#include "platform.h"
#include "renderer.h"  // FrameInput
#include "runtime/frame_state.h"
#include "runtime/panel.h"
#include "runtime/runtime.h"

namespace meadow::view {

class ViewControls {
 public:
  // `camera`: --camera's position and target, which every scene keeps; none: the scene's own.
  explicit ViewControls(std::optional<std::pair<glm::vec3, glm::vec3>> camera);

  // A new scene pack: its tour, settings and look. A reload keeps the camera and the toggles;
  // `before_first_frame`: the scene's start (night, rain, fog) is taken too.
  void take_scene(const pack::Pack& scene, bool before_first_frame);
  // Another scene replaces this one: the old scene's camera, tour, look and settings end with
  // it (the toggles stay).
  void forget_scene();
  // The ground the camera stays above, from the static pack the renderer holds (taken again
  // whenever it changes: a reload, another scene); null: none.
  void take_ground(const pack::Pack* static_pack);

  // A key pressed (by a person or by --press): its toggle, its message on stdout.
  void press(Key key, Platform& platform);
  // Moves the camera by `dt` seconds: in a counted frame (`counting`) to `view` (--views'
  // camera for the frame, if any) first; then along the tour (its baked path, as it is) or in
  // free flight, kept in the world. In a counted frame the weather and time of day move on too.
  void move(float dt, bool counting, const std::pair<glm::vec3, glm::vec3>* view);
  // The frame's camera, projection and world for a `width` x `height` picture at `time`.
  FrameInput frame_input(int width, int height, float time, const pack::Pack* rigs) const;

  // The window's panel: what it shows, and what its widgets made of that (runtime/panel.h).
  PanelValues panel_values() const { return meadow::view::panel_values(state_, env_, motion_); }
  void edit(const PanelValues& edited) { apply_panel(edited, state_, env_, motion_); }

  bool quit() const { return state_.quit; }
  const ViewState& state() const { return state_; }
  const Environment& environment() const { return env_; }
  const Camera& camera() const { return camera_; }
  InputState& input() { return input_; }
  // --seed: the storm's strikes.
  void set_seed(uint32_t seed) { env_.seed = seed; }
  // --wind: the scene's wind times `times`.
  void set_wind(float times) { state_.wind = times; }

 private:
  std::optional<std::pair<glm::vec3, glm::vec3>> given_camera_;
  Camera camera_{glm::vec3(27, 8, -3.5f), glm::vec3(0, 2, 0)};
  bool camera_set_ = false;  // by --camera or the scene: a reload keeps it
  ViewState state_;
  Environment env_;
  MotionSettings motion_;
  TourPlayer tour_;
  InputState input_;
  pack::SceneSettings settings_{};
  bool have_settings_ = false;
  SceneLook look_;
  // Where the free-flight camera may go: the scene pack's bounds, the static pack's ground.
  CameraLimits limits_;
  uint64_t ground_of_ = 0;  // content hash of the static pack `limits_.ground` came from; 0: none
};

}  // namespace meadow::view
