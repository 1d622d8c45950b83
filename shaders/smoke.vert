// Smoke and fire: every particle of every emitter from one instanced draw, nothing kept on the
// CPU. A particle's place is a closed-form function of its emitter, its slot, the time and the
// wind, so any frame can be drawn on its own and a fixed clock gives the same picture. Each slot
// lives one particle after another: its life starts at a staggered moment, and each new life
// (a cycle) draws new random numbers. Smoke rises, slowing as it cools, drifts downwind more
// the higher it gets, grows and thins out; it is lit by the sky, the sun or moon and the point
// lights near it, and fogged as the scene is. A fire's flames lick up and narrow, its sparks fly
// up and fade, both added to what is behind them, and its smoke rises from above the flames.
#include "frame.glsl"
#include "fog.glsl"
#include "lighting.glsl"
#include "precipitation.glsl"

layout(location = MEADOW_LOC_EMITTERS) uniform vec4 u_emitters[2 * MEADOW_MAX_EMITTERS];
layout(location = MEADOW_LOC_EMITTER_COUNT) uniform int u_emitter_count;

out vec2 v_quad;        // -1..1 across the particle
out vec3 v_color;       // what it shows (tonemapped), before its alpha
out float v_alpha;
out float v_distance;   // from the eye to its centre (m)
out float v_soft;       // the depth (m) over which it fades into what lies behind it
flat out int v_added;   // fire: added to the scene, not blended over it
flat out float v_seed;  // its own pattern (smoke.frag)

struct Particle {
  vec3 position;
  float radius;   // m
  vec3 radiance;  // fire's own light, as it adds to the picture; smoke is lit instead
  float alpha;
  bool added;
};

// The slot's life at this time: its age (s) and the cycle's random numbers' key.
float life_of(uint key, float slot, float slots, float life, out uint cycle_key) {
  float t = time + life * (slot + 0.5 * random01(key, 0u)) / slots;
  float cycle = floor(t / life);
  cycle_key = hash(key ^ (uint(cycle) * 0x9e3779b9u));
  return t - cycle * life;
}

// A puff of smoke `density` thick (its alpha when young) from `base`.
Particle smoke(uint key, float slot, float slots, vec3 base, float size, float density) {
  const float life = 8.0;
  uint k;
  float age = life_of(key, slot, slots, life, k);
  float u = age / life;
  // It rises at about a metre a second, slowing as it cools (7.6 m in its life).
  float rise = 1.3 * age - 0.045 * age * age;
  // The wind takes it faster as it rises out of the shelter of roofs and trees.
  float drift = (0.45 + 0.9 * wind_strength) * age * age / (age + 2.0);
  // Each puff strays further off the plume's axis as it ages, on a slow turbulent loop.
  vec3 stray = (vec3(random01(k, 1u), random01(k, 2u) * 0.4, random01(k, 3u)) * 2.0 - vec3(1.0, 0.4, 1.0)) * (0.1 + 0.16 * age);
  float phase = random01_more(k, 0u) * 6.2831853;
  stray += vec3(sin(time * 0.7 + phase + age * 0.9), 0.0, cos(time * 0.6 + phase * 1.3 + age * 0.8)) * (0.3 * u);
  Particle q;
  q.position = base + vec3(wind_direction.x * drift, rise, wind_direction.y * drift) + stray;
  q.radius = size * (0.2 + 0.2 * age) * (0.8 + 0.4 * random01_more(k, 1u));
  q.radiance = vec3(0.0);
  // Thinning as it spreads: clear at its start (a chimney shows no solid puff), gone at its end.
  q.alpha = density * smoothstep(0.0, 0.8, age) * pow(1.0 - u, 1.6);
  q.added = false;
  return q;
}

// A flame `size` high, over `base`.
Particle flame(uint key, float slot, float slots, vec3 base, float size) {
  float life = 0.45 + 0.35 * random01_more(key, 2u);
  uint k;
  float age = life_of(key, slot, slots, life, k);
  float u = age / life;
  vec2 at = (vec2(random01(k, 1u), random01(k, 2u)) * 2.0 - 1.0) * 0.28 * size * (1.0 - 0.7 * u);
  Particle q;
  q.position = base + vec3(at.x, 0.08 + 0.85 * size * u, at.y) + vec3(wind_direction.x, 0.0, wind_direction.y) * (0.25 * u * size * wind_strength);
  q.radius = size * 0.3 * (1.0 - 0.6 * u) * (0.7 + 0.6 * random01(k, 3u));
  // Yellow at the root, orange, then deep red as it dies.
  q.radiance = mix(vec3(1.0, 0.7, 0.28), vec3(0.75, 0.16, 0.02), smoothstep(0.0, 0.8, u));
  q.alpha = smoothstep(0.0, 0.12, u) * (1.0 - u) * (0.6 + 0.4 * random01_more(k, 3u));
  q.added = true;
  return q;
}

// A spark: thrown up by the fire, carried off by the wind, cooling out.
Particle spark(uint key, float slot, float slots, vec3 base, float size) {
  float life = 1.0 + 1.0 * random01_more(key, 2u);
  uint k;
  float age = life_of(key, slot, slots, life, k);
  float u = age / life;
  vec3 velocity = vec3(random01(k, 1u) - 0.5, 1.6 + 1.6 * random01(k, 2u), random01(k, 3u) - 0.5) * vec3(1.2, size, 1.2);
  float drift = (0.3 + 0.7 * wind_strength) * age * age * 0.5;
  Particle q;
  q.position = base + vec3(0.0, 0.25 * size, 0.0) + velocity * age + vec3(wind_direction.x * drift, -0.25 * age * age, wind_direction.y * drift);
  q.position.xz += 0.12 * vec2(sin(age * 9.0 + random01_more(k, 0u) * 6.28), cos(age * 7.0 + random01_more(k, 1u) * 6.28));
  q.radius = 0.012;
  q.radiance = vec3(1.0, 0.5, 0.12) * (1.0 - 0.5 * u);
  q.alpha = 1.0 - u;
  q.added = true;
  return q;
}

// The light on a puff at `p`: the sky's, the sun's or moon's (smoke scatters it every way), and
// the point lights' near it.
vec3 smoke_light(vec3 p) {
  vec3 light = ambient * 1.2 + sun_color * (0.25 * float(sun_up));
  for (int i = 0; i < point_light_count; ++i)
    light += point_lights[i].color * point_attenuation(length(point_lights[i].position - p), point_lights[i].range) * 0.2;
  return light;
}

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
  vec2 corner = corners[gl_VertexID];
  v_quad = corner;
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the view: a slot with no particle now
  int emitter = gl_InstanceID / MEADOW_EMITTER_SLOTS;
  float slot = float(gl_InstanceID % MEADOW_EMITTER_SLOTS);
  if (emitter >= u_emitter_count) return;
  vec3 base = u_emitters[2 * emitter].xyz;
  bool fire = u_emitters[2 * emitter].w > 0.5;
  float rate = u_emitters[2 * emitter + 1].x, size = u_emitters[2 * emitter + 1].y;
  uint key = hash(uint(gl_InstanceID) * 0x85ebca6bu + 0x3c6ef372u);
  v_seed = random01(key, 1u) * 6.2831853;

  Particle q;
  if (fire) {
    // A fire's slots: flames, sparks, then its smoke, each as many as its rate asks.
    float flames = floor(36.0 * rate), sparks = floor(24.0 * rate), puffs = min(floor(70.0 * rate), 100.0);
    if (slot < 36.0) {
      if (slot >= flames) return;
      q = flame(key, slot, flames, base, size);
    } else if (slot < 60.0) {
      if (slot - 36.0 >= sparks) return;
      q = spark(key, slot - 36.0, sparks, base, size);
    } else {
      if (slot - 60.0 >= puffs) return;
      q = smoke(key, slot - 60.0, puffs, base + vec3(0.0, 0.9 * size, 0.0), 0.8 * size, 0.22);
    }
  } else {
    float puffs = min(floor(110.0 * rate), float(MEADOW_EMITTER_SLOTS));
    if (slot >= puffs) return;
    q = smoke(key, slot, puffs, base, size, 0.42);
  }

  vec3 to_eye = camera_pos - q.position;
  float dist = length(to_eye);
  // A spark is at least about a pixel and a half across at any distance, fainter as it widens.
  float radius = q.radius;
  if (q.added && radius < 0.05) {
    radius = max(q.radius, 1.5 * dist * pixel_angle);
    q.alpha *= min(1.0, pow(q.radius / radius, 1.5) * 2.0);
  }
  vec3 right = normalize(cross(vec3(0.0, 1.0, 0.0), to_eye));
  if (dot(right, right) < 1e-6) right = vec3(1.0, 0.0, 0.0);
  vec3 up = normalize(cross(to_eye, right));
  vec3 world = q.position + (right * corner.x + up * corner.y) * radius;
  vec3 radiance = q.added ? q.radiance : vec3(0.4, 0.39, 0.37) * smoke_light(q.position);
  float fog = fog_amount(dist, q.position.y);
  if (q.added) radiance *= 1.0 - fog;
  else radiance = mix(radiance, fog_color_towards(-to_eye / max(dist, 1e-4)), fog);
  // Fire's light is added as it is (a tonemapped glow would whiten what it is added to).
  v_color = q.added ? radiance * exposure : tonemap(radiance * exposure);
  v_alpha = q.alpha * clamp(dist / 1.0, 0.0, 1.0);  // at the lens a puff would fill the view
  v_distance = dist;
  v_soft = max(radius, 0.05);
  v_added = q.added ? 1 : 0;
  gl_Position = view_proj * vec4(world, 1.0);
}
