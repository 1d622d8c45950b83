// The sky: its light along each view ray (sky.glsl), with fog at the horizon reckoned as the
// terrain's (fog.glsl), so the two meet without a line.
layout(early_fragment_tests) in;  // drawn last, at the far plane: only where nothing is
#include "frame.glsl"
MEADOW_COUNT_SHADED
#include "fog.glsl"
#include "lighting.glsl"
#include "sky.glsl"

in vec2 v_ndc;
out vec4 frag;

void main() {
  if (count_shaded != 0) atomicCounterIncrement(shaded_fragments);
  // The point on the far plane (depth 0) under this pixel, kilometres out: the ray towards it
  // from a camera kilometres from the origin keeps its direction in float, where one to the
  // near plane (depth 1, 0.1 m away) would not.
  vec4 far = inv_view_proj * vec4(v_ndc, 0.0, 1.0);
  vec3 dir = normalize(far.xyz / far.w - camera_pos.xyz);
  vec3 color = sky_light(dir, -1.0, true);
  if (fog_density > 0.0) {
    // A ray to the sky crosses fog over fog_sky_distance metres, thinning with height as it climbs.
    float reach = fog_sky_distance;
    float amount = fog_amount(reach, camera_pos.y + dir.y * reach);
    color = mix(color, fog_color_towards(dir), amount);
  }
  // The cube faces hold the sky's light (rendered with Blender's Standard view: radiance, clipped
  // at 1), so it takes the same tone curve as everything else, as in Blender's Filmic view.
  frag = vec4(tonemap(color * exposure), 1.0);
}
