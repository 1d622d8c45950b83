// The sky occluder (frame block: sky_matrix, sky_occluder_*; passes/sky_occluder.h): a depth
// map of the roofs and ground seen from straight above, in a square around the camera, which
// tells how open to the sky a point is (mesh.frag) and where rain meets a surface (rain.vert).
// Each stage binds the map as it reads it: compared (MEADOW_TEX_SKY_OCCLUDER) or as depths
// (MEADOW_TEX_SKY_HEIGHTS).
#ifndef MEADOW_SKY_OCCLUDER_GLSL
#define MEADOW_SKY_OCCLUDER_GLSL
#include "frame.glsl"

// Where world point `p` falls in the map (`at`: xy texture coordinates, z depth 0..1), and
// whether the map covers it: false when no occluder is drawn or p lies outside its square.
bool sky_occluder_at(vec3 p, out vec3 at) {
  vec4 q = sky_matrix * vec4(p, 1.0);
  at = q.xyz / q.w;
  return sky_occluder_drawn != 0 && all(greaterThanEqual(at.xy, vec2(0.0))) &&
         all(lessThanEqual(at.xy, vec2(1.0)));
}

#endif
