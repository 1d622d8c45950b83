#include "runtime/frame_state.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace meadow::view {

SceneLook scene_look(const pack::Pack& p) {
  SceneLook look;
  for (const pack::Light& l : p.table<pack::Light>()) {
    if (l.type == uint8_t(pack::LightType::Directional)) {
      look.sun_direction = glm::make_vec3(l.direction);
      look.sun_color = glm::make_vec3(l.color) * l.intensity;
      break;
    }
  }
  for (const pack::Light& l : p.table<pack::Light>())
    if (l.type != uint8_t(pack::LightType::Directional))
      look.point_lights.push_back({glm::make_vec3(l.position), glm::make_vec3(l.color) * l.intensity, l.range});
  if (const auto* sky = p.single<pack::Sky>()) {
    look.day_ambient = glm::make_vec3(sky->day_ambient);
    look.night_ambient = glm::make_vec3(sky->night_ambient);
    look.moon_color = glm::make_vec3(sky->night_sun_color);
  }
  if (const auto* set = p.single<pack::SceneSettings>()) look.fog_color = glm::make_vec3(set->fog_color);
  return look;
}

void Environment::snap(const ViewState& s) {
  night = s.night ? 1.0f : 0.0f;
  wetness = s.rain ? 1.0f : 0.0f;
}

void Environment::step(const ViewState& s, float) { snap(s); }

FrameState frame_state(const SceneLook& look, const Environment& env, const ViewState& s) {
  FrameState f;
  const glm::vec3 sun = glm::vec3(glm::rotate(glm::mat4(1.0f), glm::radians(s.sun_angle_degrees), glm::vec3(0, 1, 0)) *
                                  glm::vec4(look.sun_direction, 0.0f));
  if (env.night >= 0.5f) {
    // The moon: dim, cool, from the other side of the sky.
    f.light_direction = glm::vec3(-sun.x, sun.y, -sun.z);
    f.light_color = look.moon_color;
    f.ambient = look.night_ambient;
    f.night = 1.0f;
  } else {
    f.light_direction = sun;
    f.light_color = look.sun_color;
    f.ambient = look.day_ambient;
  }
  if (s.fog) {
    f.fog_density = s.fog_density;
    f.fog_color = env.night >= 0.5f ? look.fog_color * 0.08f : look.fog_color;
  }
  f.wetness = env.wetness;
  f.wind_strength = look.wind_strength;
  if (s.point_lights) f.point_lights = look.point_lights;
  return f;
}

}  // namespace meadow::view
