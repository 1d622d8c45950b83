// The state of the world for one frame, as plain data: the key light (sun or moon), the sky's
// day/night blend, ambient light, exposure, fog, wetness, wind and the point lights. It is a
// function of the scene's look, of the environment's slow variables (time of day, wetness) and
// of the toggles, so tests can check it without GL and the renderer only draws what it is told.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "meadow/pack/reader.h"
#include "runtime/runtime.h"
#include "runtime/sky_light.h"
#include "runtime/storm.h"

namespace meadow::view {

struct PointLight {
  glm::vec3 position;
  glm::vec3 color;  // times intensity
  float range;
  bool night_only = false;  // a street lamp: dark by day, fading in as night falls
  bool flickers = false;    // a fire's light (a fire emitter lies within kFireLightReach)
};

// A place that gives off smoke or fire (the scene pack's Emitters; passes/smoke.h draws them).
struct Emitter {
  glm::vec3 position{0.0f};
  pack::EmitterKind kind = pack::EmitterKind::Smoke;
  float rate = 1.0f;  // times the kind's own number of particles
  float size = 1.0f;  // times the kind's own particle size
};

// A point light this close (m) to a fire emitter is the fire's own: it flickers with it.
inline constexpr float kFireLightReach = 2.5f;

// What a scene pack says about light, sky and weather; a scene without a scene pack (or with
// parts missing) gets these defaults.
struct SceneLook {
  glm::vec3 sun_direction{-0.4f, -0.8f, -0.45f};  // the way sunlight travels, by day
  glm::vec3 sun_color{3.0f, 2.85f, 2.6f};          // linear rgb times intensity
  glm::vec3 moon_color{0.35f, 0.4f, 0.55f};
  glm::vec3 day_ambient{0.32f, 0.36f, 0.42f};
  glm::vec3 night_ambient{0.03f, 0.04f, 0.08f};
  glm::vec3 fog_color{0.7f};  // by day
  // The light of the sky cubemaps on surfaces; when the scene has no day sky, the ambient
  // colours above light everything instead.
  SkyLight day_sky, night_sky;
  std::vector<PointLight> point_lights;
  std::vector<Emitter> emitters;
  uint32_t rain_drops = 6000;  // at full rain
  float rain_speed = 14.0f;    // m/s
  float rain_radius = 35.0f;   // m around the camera
  uint32_t snow_flakes = 5000;  // in full snow, in the same cylinder as the rain
  float snow_speed = 1.2f;      // m/s, their mean fall
  float haze_distance = 0;     // m (aerial perspective, in clear air); 0: none
};

// Reads the look from a scene pack's lights, sky and settings.
SceneLook scene_look(const pack::Pack& scene);

// The slow variables of the world, which follow the toggles over time instead of jumping.
struct Environment {
  float night = 0;    // 0 full day .. 1 full night
  float rain = 0;     // 0 none .. 1 full rain (it sets in and eases off over a second)
  float wetness = 0;  // 0 dry .. 1 soaked (follows the rain over seconds)
  float snow = 0;        // 0 none .. 1 full snow (it sets in and eases off over two seconds)
  float snow_cover = 0;  // 0 bare .. 1 white: settles over 20 s of snow, melts over a minute
  float storm = 0;        // 0 none .. 1 a full thunderstorm (it darkens in and clears over two seconds)
  float storm_clock = 0;  // s since T began the storm (runtime/storm.h times its strikes by it)
  uint32_t seed = 1;      // --seed: the storm's strikes

  // Takes the state the toggles ask for at once (start-up, a scene that starts at night).
  void snap(const ViewState& state);
  // Moves towards the state the toggles ask for, by `dt` seconds.
  void step(const ViewState& state, float dt);
};

struct FrameState {
  glm::vec3 light_direction{0, -1, 0};  // the way the key light (sun or moon) travels
  glm::vec3 light_color{1.0f};          // linear rgb times intensity
  bool light_up = true;                 // false when the key light is below the horizon
  float night = 0;                      // the sky's blend, 0 day .. 1 night
  glm::vec3 ambient{0.3f};  // what lights a surface facing up, from the sky (as sky.eval(up))
  SkyLight sky;             // the sky's light by direction, when the scene has a sky
  glm::vec3 ground_bounce{0.0f};  // light the ground reflects up, for surfaces facing down
  float exposure = 1.0f;
  glm::vec3 fog_color{0.7f};
  float fog_density = 0;  // 0: off
  float fog_height_falloff = 0;  // per metre above fog_base_height; 0: the same at every height
  float fog_base_height = 0;
  float fog_inscatter = 0;       // how much the fog brightens towards the sun
  float fog_sky_distance = 120;  // metres of fog a ray to the sky crosses at the horizon
  // Aerial perspective (the scene's, thicker in rain): the distance (m) at which the air between
  // hides 63% of a surface behind the sky's own colour. 0: none.
  float haze_distance = 0;
  float wetness = 0;
  float overcast = 0;       // rain clouds: the sky greys, the sun dims
  uint32_t rain_drops = 0;  // drawn this frame; 0: no rain
  float rain_speed = 14.0f, rain_radius = 35.0f;
  uint32_t snow_flakes = 0;  // drawn this frame; 0: no snow falling
  float snow_speed = 1.2f;
  float snow_cover = 0;      // how white what faces up and lies open has turned
  // Lightning: how bright the flash is (0..1), the way its light travels, its colour times
  // intensity, and the bolt drawn this frame (while it is young).
  float flash = 0;
  glm::vec3 flash_direction{0, -1, 0};
  glm::vec3 flash_color{0.0f};
  std::optional<Strike> bolt;
  float bolt_age = 0;
  glm::vec2 wind_direction{1, 0};  // over the ground, unit
  float wind_strength = 1.0f;      // times each tree's own (the scene's wind, cooked into the trees): --wind
  std::vector<PointLight> point_lights;  // those shining: switched on and, if night only, not by full day
  std::vector<Emitter> emitters;         // the smoke and fire drawn
};

FrameState frame_state(const SceneLook& look, const Environment& env, const ViewState& state);

// How bright a fire's light is at `time` (s), about 1: a few unrelated wavers and quick
// flutters, the same at the same time (goldens and --fixed-dt stay reproducible). `phase`
// gives each fire its own (flicker takes it from the light's place).
float fire_flicker(float time, float phase);
// What a light's colour is scaled by at `time`: fire_flicker for a fire's light
// (PointLight::flickers), else 1. The renderer applies it while it draws the fires (--smoke).
float flicker(const PointLight& light, float time);

}  // namespace meadow::view
