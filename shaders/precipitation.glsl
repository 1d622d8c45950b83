// What rain and snow share (rain.vert, snow.vert): each drop's or flake's random numbers from
// its instance id and the seed, and the height of the first surface under the sky at a point
// (the sky occluder's roofs and ground, read as depths).
#ifndef MEADOW_PRECIPITATION_GLSL
#define MEADOW_PRECIPITATION_GLSL
#include "frame.glsl"
#include "sky_occluder.glsl"
layout(binding = MEADOW_TEX_SKY_HEIGHTS) uniform sampler2D u_occluder;  // the same map, as depths

uint hash(uint x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}
float random01(uint drop, uint k) { return float(hash(drop * 4u + k + hash(floatBitsToUint(rain_seed)))) / 4294967295.0; }
// Four more numbers a drop (k 0..3), apart from random01's (whose k 4 and 5 are the next drop's 0 and 1).
float random01_more(uint drop, uint k) { return random01(hash(drop ^ 0x68e31da4u), k); }

// The height of the first surface below the sky at xz, and whether the occluder covers xz.
float surface_height(vec2 xz, out bool known) {
  vec3 at;
  known = sky_occluder_at(vec3(xz.x, 0.0, xz.y), at);
  if (!known) return -1e9;
  return sky_occluder_top - texture(u_occluder, at.xy).r * sky_occluder_range;
}

#endif
