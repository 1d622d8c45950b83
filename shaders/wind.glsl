// Wind on trees, the same in every pass that draws them (depth prepass, shading, shadows), so
// shadows and depth move with the leaves. `local` is the vertex in the tree's own frame (its
// base at the origin), `phase` the tree's own (the packs carry it), `strength` the tree's.
// The trunk bends with the square of the height; leaves, away from the trunk's axis, flutter
// on top at a higher frequency. Scene strength and direction come from the frame block (wind_*).
#ifndef MEADOW_WIND_GLSL
#define MEADOW_WIND_GLSL
#include "frame.glsl"
vec3 wind_offset(vec3 local, float phase, float strength) {
  float s = strength * wind_strength;
  if (s <= 0.0) return vec3(0.0);
  float t = time;
  float h = max(local.y, 0.0);
  // The sway: a lean downwind that breathes with slow gusts, and a little across the wind.
  float gust = 0.6 + 0.4 * sin(t * 0.37 + phase * 0.5) * sin(t * 0.23 + phase);
  float along = (0.55 + 0.45 * sin(t * 1.3 + phase)) * gust;
  float across = 0.3 * sin(t * 0.9 + phase * 1.7);
  vec2 dir = wind_direction;
  vec2 side = vec2(-dir.y, dir.x);
  vec2 bend = (dir * along + side * across) * (0.004 * h * h * s);
  // The flutter: leaves far from the axis shiver; the trunk (near the axis) does not.
  float reach = clamp(length(local.xz) - 0.25, 0.0, 2.0);
  vec3 flutter = vec3(sin(t * 7.1 + phase * 3.0 + local.y * 2.3), sin(t * 9.3 + local.x * 3.1 + phase),
                      sin(t * 8.2 + local.z * 2.7 + phase * 2.0)) * (0.025 * reach * s);
  return vec3(bend.x, 0.0, bend.y) + flutter;
}

#endif
