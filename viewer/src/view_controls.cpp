#include "view_controls.h"

#include <algorithm>
#include <cstdio>
#include <glm/gtc/type_ptr.hpp>

namespace meadow::view {

ViewControls::ViewControls(std::optional<std::pair<glm::vec3, glm::vec3>> camera) : given_camera_(camera) {
  if (given_camera_) {
    camera_.look_at(given_camera_->first, given_camera_->second);
    camera_set_ = true;
  }
}

void ViewControls::take_scene(const pack::Pack& p, bool before_first_frame) {
  const auto samples = p.table<pack::TourSample>();
  tour_ = TourPlayer(std::vector<pack::TourSample>(samples.begin(), samples.end()));
  state_.touring = false;
  look_ = scene_look(p);
  limits_.set_bounds(p.single<pack::CameraBounds>());
  const pack::SceneSettings* set = p.single<pack::SceneSettings>();
  if (!set) return;
  settings_ = *set;
  have_settings_ = true;
  if (settings_.move_speed > 0) motion_.move_speed = settings_.move_speed;
  if (!camera_set_) {
    camera_.look_at(glm::make_vec3(settings_.camera_position), glm::make_vec3(settings_.camera_target));
    camera_set_ = true;
  }
  state_.fog_density = settings_.fog_density;
  state_.fog_step = settings_.fog_density_step;
  if (before_first_frame) {
    state_.fog = settings_.fog_enabled;
    state_.rain = settings_.rain_enabled;
    state_.night = settings_.start_at_night;
    env_.snap(state_);
  }
}

void ViewControls::forget_scene() {
  camera_set_ = given_camera_.has_value();
  have_settings_ = false;
  state_.touring = false;  // the old scene's tour and look end with it
  tour_ = TourPlayer();
  look_ = SceneLook{};
  motion_ = MotionSettings{};
  limits_ = CameraLimits{};
  ground_of_ = 0;
}

void ViewControls::take_ground(const pack::Pack* static_pack) {
  if (const uint64_t h = static_pack ? static_pack->header().content_hash : 0; h != ground_of_) {
    limits_.ground = static_pack ? Heightfield::of(*static_pack) : Heightfield();
    ground_of_ = h;
  }
}

void ViewControls::press(Key k, Platform& platform) {
  const bool was_captured = state_.mouse_captured;
  KeyResult r = press_key(k, state_, camera_);
  if (!r.message.empty()) {
    std::printf("%s\n", r.message.c_str());
    std::fflush(stdout);
  }
  if (state_.mouse_captured != was_captured) platform.set_mouse_capture(state_.mouse_captured);
  if (r.tour_toggled && state_.touring) {
    if (tour_.empty()) {
      std::fprintf(stderr, "meadow-view: the scene has no tour\n");
      state_.touring = false;
    } else {
      tour_.start();
    }
  }
}

void ViewControls::move(float dt, bool counting, const std::pair<glm::vec3, glm::vec3>* view) {
  if (counting && view) camera_.look_at(view->first, view->second);
  if (state_.touring) {
    if (!tour_.advance(dt)) state_.touring = false;
    camera_.look_at(tour_.position(), tour_.target());
  } else {
    apply_motion(input_, state_, motion_, dt, camera_);
    camera_.set_position(clamp_to_limits(camera_.position(), limits_));
  }
  if (counting) env_.step(state_, dt);
}

FrameInput ViewControls::frame_input(int width, int height, float time, const pack::Pack* rigs) const {
  FrameInput fi;
  const float aspect = float(width) / float(std::max(height, 1));
  const float fov = glm::radians(have_settings_ ? settings_.fov_y_degrees : 60.0f);
  fi.view = camera_.view();
  fi.near_plane = have_settings_ ? settings_.near_plane : 0.1f;
  fi.proj = camera_projection(fov, aspect, fi.near_plane, have_settings_ ? settings_.far_plane : 3000.0f);
  fi.camera_position = camera_.position();
  fi.fov_y_radians = fov;
  fi.shadow_view = state_.shadow_view;
  fi.pixel_angle = fov / float(std::max(height, 1));
  fi.time = time;
  fi.mode = state_.mode;
  fi.world = frame_state(look_, env_, state_);
  if (rigs) fi.rig_transforms = rig_transforms(*rigs, time);
  return fi;
}

}  // namespace meadow::view
