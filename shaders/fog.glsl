// Fog (frame block: fog_*): the original's squared exponential of distance, made
// denser low down (a height falloff, so it pools in the valley and over the lake) and brighter
// towards the sun (in-scattering). The sky uses the same functions, so at the horizon it
// matches the fogged terrain and no hard line shows where the terrain ends.
#ifndef MEADOW_FOG_GLSL
#define MEADOW_FOG_GLSL
#include "frame.glsl"

// The mean of the height falloff along a ray from height y0 to y1: 1 below the fog's base,
// exp(-k h) at h above it, integrated over the part of the ray on each side.
float fog_height_mean(float y0, float y1) {
  float k = fog_falloff;
  if (k <= 0.0) return 1.0;
  float lo = min(y0, y1) - fog_base, hi = max(y0, y1) - fog_base;
  float span = hi - lo;
  if (span < 1e-3) return exp(-k * max(lo, 0.0));
  float below = clamp(-lo, 0.0, span);  // the length under the base, at full density
  float a = max(lo, 0.0), b = max(hi, 0.0);
  return (below + (exp(-k * a) - exp(-k * b)) / k) / span;
}

// How much fog lies over a ray of `dist` metres from height `from` to a point at height `y`: 0..1.
float fog_amount_from(float from, float dist, float y) {
  if (fog_density <= 0.0) return 0.0;
  float density = fog_density * fog_height_mean(from, y);
  return 1.0 - clamp(exp(-pow(dist * density, 2.0)), 0.0, 1.0);
}

// The same from the camera.
float fog_amount(float dist, float y) { return fog_amount_from(camera_pos.y, dist, y); }

// The fog's colour seen along `view_dir` (from the camera): light scattered towards the eye
// brightens it around the sun.
vec3 fog_color_towards(vec3 view_dir) {
  vec3 c = fog_color;
  if (sun_up != 0) {
    float towards = max(dot(view_dir, -sun_dir), 0.0);
    c += sun_color * (fog_inscatter * pow(towards, 8.0) * (1.0 - night));
  }
  return c;
}

#endif
