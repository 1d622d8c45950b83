// Thunderstorms (T): when lightning strikes, where, and what a strike looks and sounds like,
// as functions of the seed and the storm's own clock (the seconds since T began it), so the
// same --seed gives the same bolts and tests need no GL. The viewer draws the bolt and the
// flash (passes/lightning.h, mesh.frag), logs each flash and its thunder in --stats and plays
// the thunder where it has an audio device (audio.h).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <vector>

namespace meadow::view {

inline constexpr float kSpeedOfSound = 343.0f;   // m/s: thunder's delay is distance / this
inline constexpr float kFlashSeconds = 0.2f;     // how long a flash lights the valley
inline constexpr float kBoltSeconds = 0.15f;     // how long the bolt itself is drawn

// One strike of a storm.
struct Strike {
  int index = 0;
  float time = 0;       // s on the storm's clock: the first 3 to 12 s after it began, each next 3 to 12 s after the last
  float azimuth = 0;    // radians about world up, from +x towards +z
  float distance = 0;   // m from the storm's centre (the camera, as the bolt is drawn), 250 to 2500
  uint32_t bolt_seed = 0;
  // Where it strikes the ground, seen from `centre`.
  glm::vec3 ground(const glm::vec3& centre) const;
  float thunder_time() const { return time + distance / kSpeedOfSound; }
};

// The storm's `index`th strike (from 0) under `seed`.
Strike strike(uint32_t seed, int index);
// The last strike at or before `clock` on the storm's clock, if any.
std::optional<Strike> last_strike(uint32_t seed, float clock);

// How bright a strike's flash is `age` seconds after it: 0..1, two quick pulses (a stroke and
// its return) fading out over kFlashSeconds; 0 before and after.
float flash_brightness(float age);

// The bolt's shape: a channel from the cloud base down to the ground, jagged by its seed, with
// a few branches that fork off it and die out. Segments in world space, each with its width's
// share (1 the main channel, less for branches).
struct BoltSegment {
  glm::vec3 a, b;
  float weight;
};
std::vector<BoltSegment> bolt_shape(uint32_t seed, const glm::vec3& ground, float cloud_height);

}  // namespace meadow::view
