#include "runtime/storm.h"

#include <algorithm>
#include <cmath>

namespace meadow::view {

namespace {

// A well-mixed 32-bit hash (the same family the rain's shader uses), as a number in [0, 1).
uint32_t mix(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}
float random01(uint32_t seed, uint32_t a, uint32_t b) {
  return float(mix(seed * 0x9e3779b9u ^ mix(a * 7919u + b)) >> 8) / float(1u << 24);
}

}  // namespace

glm::vec3 Strike::ground(const glm::vec3& centre) const {
  return glm::vec3(centre.x + std::cos(azimuth) * distance, 0.0f, centre.z + std::sin(azimuth) * distance);
}

namespace {
// The seconds from strike `index` - 1 (or the storm's start) to strike `index`.
float gap(uint32_t seed, int index) { return 3.0f + 9.0f * random01(seed, uint32_t(index), 0); }

// Strike `index`, which falls at `time`.
Strike strike_at(uint32_t seed, int index, float time) {
  Strike s;
  s.index = index;
  s.time = time;
  s.azimuth = 6.2831853f * random01(seed, uint32_t(index), 1);
  s.distance = 250.0f + 2250.0f * random01(seed, uint32_t(index), 2);
  s.bolt_seed = mix(seed ^ mix(uint32_t(index) + 0x51ed27u));
  return s;
}
}  // namespace

Strike strike(uint32_t seed, int index) {
  float time = 0;
  for (int i = 0; i <= index; ++i) time += gap(seed, i);
  return strike_at(seed, index, time);
}

// Every frame of a storm asks this: one pass over the strikes so far, the times summed as it goes.
std::optional<Strike> last_strike(uint32_t seed, float clock) {
  float time = gap(seed, 0);
  if (time > clock) return std::nullopt;
  int index = 0;
  for (float next = time + gap(seed, 1); next <= clock; next += gap(seed, index + 1)) {
    time = next;
    ++index;
  }
  return strike_at(seed, index, time);
}

float flash_brightness(float age) {
  if (age < 0.0f || age >= kFlashSeconds) return 0.0f;
  const float fade = 1.0f - age / kFlashSeconds;
  // The first stroke, a dip, and the return stroke a few hundredths of a second later.
  const float pulses = age < 0.04f ? 1.0f : age < 0.07f ? 0.35f : 0.85f;
  return fade * pulses;
}

std::vector<BoltSegment> bolt_shape(uint32_t seed, const glm::vec3& ground, float cloud_height) {
  std::vector<BoltSegment> out;
  uint32_t n = 0;
  auto r = [&](void) { return random01(seed, n++, 7) * 2.0f - 1.0f; };
  // A walk downwards in 40 steps, jagged sideways by up to their height, drawn towards the
  // striking point.
  const int steps = 40;
  const float drop = (cloud_height - ground.y) / float(steps);
  glm::vec3 p(ground.x + r() * 0.15f * cloud_height, cloud_height, ground.z + r() * 0.15f * cloud_height);
  const glm::vec3 end = ground;
  for (int i = 0; i < steps; ++i) {
    const float left = float(steps - i);
    // Drift towards the striking point, jagged.
    glm::vec3 q(p.x + (end.x - p.x) / left, p.y - drop, p.z + (end.z - p.z) / left);
    q.x += r() * drop * 1.1f;
    q.z += r() * drop * 1.1f;
    if (i == steps - 1) q = end;
    out.push_back({p, q, 1.0f});
    // Now and then a branch forks off and dies out after a few steps.
    if (i > 2 && i < steps - 4 && r() > 0.55f) {
      glm::vec3 a = q, dir = glm::normalize(glm::vec3(r(), -1.2f, r()));
      float weight = 0.5f;
      for (int k = 0; k < 5; ++k) {
        glm::vec3 b = a + dir * drop * 1.1f + glm::vec3(r(), 0.0f, r()) * drop * 0.5f;
        out.push_back({a, b, weight});
        a = b;
        weight *= 0.7f;
      }
    }
    p = q;
  }
  return out;
}

}  // namespace meadow::view
