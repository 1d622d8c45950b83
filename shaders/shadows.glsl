// Sun (or moon) shadows from the cascaded shadow maps (frame block: shadow_matrix, cascade_*,
// shadow_map_texel, tree_shadow_distance).
#ifndef MEADOW_SHADOWS_GLSL
#define MEADOW_SHADOWS_GLSL
#include "frame.glsl"
layout(binding = MEADOW_TEX_SHADOW) uniform sampler2DArrayShadow u_shadow;

// 1 lit .. 0 shadowed, in cascade c. The receiver is pushed off its surface along the normal by
// about a texel of that cascade (more where the light grazes it), which keeps acne off slopes
// without the peter-panning a large depth bias causes; the caster side has a slope-scaled
// offset (the shadow pass). A 5x5-texel kernel from 9 bilinear compare taps a texel and a half
// apart: each tap already filters 2x2 texels in hardware, so the outer ones reach the kernel's
// edge (two texels apart made it 6x6 texels, a shade softer than asked).
float shadow_in_cascade(int c, vec3 world, vec3 n, float ndl) {
  float texel = cascade_texel[c];
  vec3 p = world + n * (texel * (1.0 + 1.5 * (1.0 - ndl)));
  vec4 s = shadow_matrix[c] * vec4(p, 1.0);
  vec3 q = s.xyz / s.w;
  if (any(lessThan(q.xy, vec2(0.0))) || any(greaterThan(q.xy, vec2(1.0))) || q.z > 1.0) return 1.0;
  vec2 step = vec2(shadow_map_texel * 1.5);
  float sum = 0.0;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) sum += texture(u_shadow, vec4(q.xy + vec2(x, y) * step, float(c), q.z));
  return sum / 9.0;
}

// How far view depth `depth` lies into the blend band at cascade c's far end (cascade_band of
// that far end): 0 before it .. 1 at the end and beyond.
float cascade_blend(int c, float depth) {
  float end = cascade_end[c];
  float band = cascade_band * end;
  return clamp((depth - (end - band)) / band, 0.0, 1.0);
}

// The key light's visibility at a surface point: the cascade its view depth falls in, blended
// with the next one over the band at the cascade's far end, fading out at the last one's end.
float sun_shadow(vec3 world, vec3 n, float ndl) {
  if (tree_shadow_distance == 0.0) return 1.0;
  float depth = dot(world - camera_pos.xyz, camera_forward);
  int c = depth < cascade_end.x ? 0 : depth < cascade_end.y ? 1 : depth < cascade_end.z ? 2 : 3;
  if (depth > cascade_end[c]) return 1.0;
  float s = shadow_in_cascade(c, world, n, ndl);
  float into_band = cascade_blend(c, depth);
  if (into_band > 0.0) {
    float next = c < MEADOW_CASCADES - 1 ? shadow_in_cascade(c + 1, world, n, ndl) : 1.0;
    s = mix(s, next, into_band);
  }
  return s;
}

// How much of the key light's shading of a tree's crown the shadow maps do at a surface point: 1
// inside the cascades, falling to 0 across the last one's blend band (where sun_shadow fades to
// lit) and beyond it, and over the last tenth of the distance trees cast shadows to (they are left
// out of the shadow pass farther away); 0 without shadow maps. Where they reach, they shade a
// crown by its own leaves (the casters are alpha-tested); elsewhere mesh.frag's canopy term stands
// in for them.
float shadow_maps_reach(vec3 world) {
  if (tree_shadow_distance == 0.0) return 0.0;
  float depth = dot(world - camera_pos.xyz, camera_forward);
  float cascades = 1.0 - cascade_blend(MEADOW_CASCADES - 1, depth);
  float reach = tree_shadow_distance;
  float trees = 1.0 - clamp((length(world - camera_pos.xyz) - 0.9 * reach) / (0.1 * reach), 0.0, 1.0);
  return min(cascades, trees);
}

#endif
