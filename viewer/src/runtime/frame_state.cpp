#include "runtime/frame_state.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace meadow::view {

namespace {

// Seconds a full change takes: dusk, drying after rain, soaking in it.
constexpr float kDayNightSeconds = 5.0f;
constexpr float kWettingSeconds = 4.0f;
constexpr float kDryingSeconds = 12.0f;
constexpr float kRainSeconds = 1.0f;
constexpr float kSnowSeconds = 2.0f;
constexpr float kSettlingSeconds = 20.0f;
constexpr float kMeltingSeconds = 60.0f;
constexpr float kStormSeconds = 2.0f;
// How far below the horizon the sun sinks (and the moon starts), in radians.
constexpr float kBelowHorizon = 0.35f;
// Aerial perspective under rain: the scene's haze distance times this.
constexpr float kRainHaze = 0.2f;

float move_towards(float v, float target, float step) {
  return v < target ? std::min(v + step, target) : std::max(v - step, target);
}

float smooth(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

// A body at `elevation` radians above the horizon in the azimuth of `ground` (unit, xz): the
// direction its light travels.
glm::vec3 travel(glm::vec2 ground, float elevation) {
  return -glm::vec3(ground.x * std::cos(elevation), std::sin(elevation), ground.y * std::cos(elevation));
}

// How much of a body's light reaches the ground at an elevation: none below the horizon,
// fading in over its first few degrees.
float above_horizon(float elevation) { return smooth((std::sin(elevation) + 0.03f) / 0.2f); }

}  // namespace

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
      look.point_lights.push_back({glm::make_vec3(l.position), glm::make_vec3(l.color) * l.intensity, l.range,
                                   (l.flags & pack::kLightNightOnly) != 0});
  for (const pack::Emitter& e : p.table<pack::Emitter>())
    look.emitters.push_back({glm::make_vec3(e.position), pack::EmitterKind(e.kind), e.rate, e.size});
  for (PointLight& l : look.point_lights)
    for (const Emitter& e : look.emitters)
      if (e.kind == pack::EmitterKind::Fire && glm::distance(l.position, e.position) < kFireLightReach) l.flickers = true;
  if (const auto* sky = p.single<pack::Sky>()) {
    look.day_ambient = glm::make_vec3(sky->day_ambient);
    look.night_ambient = glm::make_vec3(sky->night_ambient);
    look.moon_color = glm::make_vec3(sky->night_sun_color);
    if (sky->day_cubemap != pack::kNone) look.day_sky = sky_light_from_cubemap(p, sky->day_cubemap);
    if (sky->night_cubemap != pack::kNone) look.night_sky = sky_light_from_cubemap(p, sky->night_cubemap);
  }
  if (const auto* set = p.single<pack::SceneSettings>()) {
    look.fog_color = glm::make_vec3(set->fog_color);
    look.rain_drops = set->rain_drop_count;
    look.haze_distance = set->haze_distance;
    if (set->rain_speed > 0) look.rain_speed = set->rain_speed;
    if (set->rain_radius > 0) look.rain_radius = set->rain_radius;
  }
  return look;
}

void Environment::snap(const ViewState& s) {
  night = s.night_goal();
  rain = wetness = s.rain ? 1.0f : 0.0f;
  snow = snow_cover = s.snow ? 1.0f : 0.0f;
  storm = s.storm ? 1.0f : 0.0f;
  storm_clock = 0;
}

void Environment::step(const ViewState& s, float dt) {
  night = move_towards(night, s.night_goal(), dt / kDayNightSeconds);
  rain = move_towards(rain, s.rain ? 1.0f : 0.0f, dt / kRainSeconds);
  wetness = move_towards(wetness, s.rain ? 1.0f : 0.0f, dt / (s.rain ? kWettingSeconds : kDryingSeconds));
  snow = move_towards(snow, s.snow ? 1.0f : 0.0f, dt / kSnowSeconds);
  snow_cover = move_towards(snow_cover, s.snow ? 1.0f : 0.0f, dt / (s.snow ? kSettlingSeconds : kMeltingSeconds));
  storm = move_towards(storm, s.storm ? 1.0f : 0.0f, dt / kStormSeconds);
  storm_clock = s.storm ? storm_clock + dt : 0.0f;
}

// What falls and what it leaves: the rain's drops and wetness, the snow's flakes and cover.
static void precipitation(const SceneLook& look, const Environment& env, FrameState& f) {
  f.wetness = env.wetness;
  f.rain_drops = uint32_t(float(look.rain_drops) * env.rain + 0.5f);
  f.rain_speed = look.rain_speed;
  f.rain_radius = look.rain_radius;
  f.snow_flakes = uint32_t(float(look.snow_flakes) * env.snow + 0.5f);
  f.snow_speed = look.snow_speed;
  f.snow_cover = env.snow_cover;
  if (env.storm_clock <= 0.0f) return;
  // Lightning: the flash of the last strike, from its direction and a little above.
  if (const std::optional<Strike> last = last_strike(env.seed, env.storm_clock)) {
    const float age = env.storm_clock - last->time;
    f.flash = flash_brightness(age);
    f.flash_direction = glm::normalize(glm::vec3(-std::cos(last->azimuth), -0.6f, -std::sin(last->azimuth)));
    // Brighter than the sun for an instant; nearer strikes light the valley more (at 2.5 km,
    // 0.4 of a strike overhead).
    f.flash_color = glm::vec3(14.0f, 15.0f, 19.0f) * (1.0f / (1.0f + last->distance / 1500.0f));
    if (age < kBoltSeconds) {
      f.bolt = last;
      f.bolt_age = age;
    }
  }
}

FrameState frame_state(const SceneLook& look, const Environment& env, const ViewState& s) {
  FrameState f;
  const float dusk = smooth(env.night);  // eased, so the change starts and ends gently
  f.night = dusk;

  // The sun sinks along its azimuth (turned by 5 and 6) and the moon rises opposite it, to the
  // height the sun had, in the first half of the change: at full night the moon stands where
  // the original put it.
  const glm::vec3 sun_day = glm::normalize(glm::vec3(
      glm::rotate(glm::mat4(1.0f), glm::radians(s.sun_angle_degrees), glm::vec3(0, 1, 0)) * glm::vec4(look.sun_direction, 0.0f)));
  const float noon = std::asin(std::clamp(-sun_day.y, -1.0f, 1.0f));
  glm::vec2 ground(-sun_day.x, -sun_day.z);
  ground = glm::length(ground) > 1e-5f ? glm::normalize(ground) : glm::vec2(1, 0);
  const float sun_elevation = noon - dusk * (noon + kBelowHorizon);
  const float moon_elevation = -kBelowHorizon + std::min(dusk * 2.0f, 1.0f) * (noon + kBelowHorizon);
  // Near the horizon the sun reddens (a longer path through the air).
  const float low = 1.0f - smooth(std::sin(sun_elevation) / 0.6f);
  const glm::vec3 sun = look.sun_color * above_horizon(sun_elevation) * glm::mix(glm::vec3(1.0f), glm::vec3(1.0f, 0.6f, 0.35f), low);
  const glm::vec3 moon = look.moon_color * above_horizon(moon_elevation);
  // One key light casts the shadows: whichever lights a level field more. The moon is fully up
  // before the setting sun falls below it, so the light on the field falls steadily through the
  // change, and the key light changes hands where both give the same.
  auto field = [](glm::vec3 c, float elevation) {
    return glm::dot(c, glm::vec3(0.2126f, 0.7152f, 0.0722f)) * std::max(std::sin(elevation), 0.0f);
  };
  const bool by_sun = field(sun, sun_elevation) >= field(moon, moon_elevation);
  f.light_direction = by_sun ? (dusk == 0.0f ? sun_day : travel(ground, sun_elevation)) : travel(-ground, moon_elevation);
  // Rain clouds dim the key light and grey the sky; the ambient light loses some colour. Snow
  // clouds a little less, and their light is colder.
  f.overcast = smooth(std::max(env.rain, 0.75f * env.snow)) * 0.8f + 0.2f * smooth(env.storm);
  f.light_color = (by_sun ? sun : moon) * (1.0f - 0.6f * f.overcast);
  f.light_color *= glm::mix(glm::vec3(1.0f), glm::vec3(0.88f, 0.95f, 1.08f), smooth(env.snow));
  f.light_up = glm::dot(f.light_color, glm::vec3(1.0f)) > 0.0f;

  // The sky's light: the day sky's, fading into the night sky's (or, without a night sky, into
  // the day's scaled to the night ambient); rain clouds take some of its colour.
  auto grey = [](glm::vec3 c) { return glm::vec3(glm::dot(c, glm::vec3(1.0f / 3.0f))); };
  if (look.day_sky.valid) {
    f.sky.valid = true;
    const float night_scale = glm::dot(look.night_ambient, glm::vec3(1.0f)) / std::max(glm::dot(look.day_ambient, glm::vec3(1.0f)), 1e-4f);
    for (size_t i = 0; i < 9; ++i) {
      const glm::vec3 night = look.night_sky.valid ? look.night_sky.sh[i] : look.day_sky.sh[i] * night_scale;
      const glm::vec3 c = glm::mix(look.day_sky.sh[i], night, dusk);
      // A thunderstorm's clouds are darker still.
      f.sky.sh[i] = glm::mix(c, grey(c), 0.5f * f.overcast) * (1.0f - 0.5f * smooth(env.storm));
    }
    f.ambient = f.sky.eval(glm::vec3(0, 1, 0));
    // The ground (taken as a mid green-grey of albedo 0.18) reflects the sky and the key light.
    const float key_on_ground = std::max(-glm::normalize(f.light_direction).y, 0.0f);
    f.ground_bounce = 0.18f * (f.ambient + f.light_color * key_on_ground * 0.31830989f) * glm::vec3(0.85f, 1.0f, 0.75f);
  } else {
    f.ambient = glm::mix(look.day_ambient, look.night_ambient, dusk);
    f.ambient = glm::mix(f.ambient, grey(f.ambient), 0.5f * f.overcast) * (1.0f - 0.5f * smooth(env.storm));
  }
  f.exposure = 1.0f;
  if (s.fog) {
    f.fog_density = s.fog_density;
    f.fog_color = glm::mix(look.fog_color, look.fog_color * 0.08f, dusk);
  }
  f.fog_height_falloff = 0.07f;
  f.fog_base_height = 0.0f;
  f.fog_inscatter = 0.12f;
  // The scene's clear air (mountains kilometres off show as blue-grey shapes); rain thickens it
  // to a fifth of that.
  f.haze_distance = look.haze_distance * glm::mix(1.0f, kRainHaze, f.overcast);
  precipitation(look, env, f);
  f.wind_direction = glm::normalize(glm::vec2(0.8f, 0.6f));
  f.wind_strength = s.wind;
  // L switches them all; a night-only lamp shines as much as it is night (the eased blend, so
  // the lamps come up with the dusk and go out with the dawn), and not at all by full day.
  if (s.point_lights)
    for (PointLight l : look.point_lights) {
      if (l.night_only) l.color *= dusk;
      if (l.color != glm::vec3(0.0f)) f.point_lights.push_back(l);
    }
  f.emitters = look.emitters;
  return f;
}

float fire_flicker(float time, float p) {
  const float waver = 0.08f * std::sin(time * 2.3f + p) + 0.06f * std::sin(time * 3.7f + 2.1f * p) * std::sin(time * 0.9f + p);
  const float flutter = 0.05f * std::sin(time * 11.0f + 0.7f * p) + 0.035f * std::sin(time * 17.3f + 1.3f * p);
  return 0.95f + waver + flutter;
}

float flicker(const PointLight& l, float time) {
  return l.flickers ? fire_flicker(time, 0.37f * l.position.x + 0.61f * l.position.z) : 1.0f;
}

}  // namespace meadow::view
