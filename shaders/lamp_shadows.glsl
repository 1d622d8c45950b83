// Lamp (point light) shadows from the lamps' cube maps (passes/lamp_shadows.h; frame block:
// point_lights[i].shadow_map, lamp_shadow_texel).
#ifndef MEADOW_LAMP_SHADOWS_GLSL
#define MEADOW_LAMP_SHADOWS_GLSL
#include "frame.glsl"
layout(binding = MEADOW_TEX_LAMP_SHADOWS) uniform samplerCubeArrayShadow u_lamp_shadows;

// 1 lit .. 0 shadowed: how much of lamp i's light reaches `world`, on a surface facing `n`
// (towards the lamp). The point is pushed off its surface by about a texel of the map there
// (more where the light grazes it), as the sun's shadows do; the map stores the distance from
// the lamp over its range, compared at four taps a texel and a half around the direction, each
// of which filters 2x2 texels in hardware: soft edges about four texels wide.
float lamp_shadow(int i, vec3 world, vec3 n, float ndl) {
  int layer = point_lights[i].shadow_map;
  if (layer < 0) return 1.0;
  vec3 d = world - point_lights[i].position;
  vec3 a = abs(d);
  float texel = 2.0 * max(a.x, max(a.y, a.z)) * lamp_shadow_texel;  // metres a texel spans there
  vec3 p = world + n * (texel * (1.0 + 2.0 * (1.0 - ndl)));
  vec3 to = p - point_lights[i].position;
  float r = length(to);
  float ref = r / point_lights[i].range - texel * 0.5 / point_lights[i].range;
  // Two directions across the one the lamp looks along.
  vec3 dir = to / max(r, 1e-4);
  vec3 side = normalize(cross(dir, abs(dir.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
  vec3 over = cross(dir, side);
  float spread = 1.5 * texel / max(r, 1e-4);
  float sum = 0.0;
  sum += texture(u_lamp_shadows, vec4(dir + (side + over) * spread, float(layer)), ref);
  sum += texture(u_lamp_shadows, vec4(dir + (side - over) * spread, float(layer)), ref);
  sum += texture(u_lamp_shadows, vec4(dir - (side + over) * spread, float(layer)), ref);
  sum += texture(u_lamp_shadows, vec4(dir - (side - over) * spread, float(layer)), ref);
  return sum * 0.25;
}

#endif
