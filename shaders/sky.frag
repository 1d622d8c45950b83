// The sky: its light along each view ray (sky.glsl), with fog at the horizon reckoned as the
// terrain's (fog.glsl), so the two meet without a line.
layout(early_fragment_tests) in;  // drawn last, at the far plane: only where nothing is
#include "frame.glsl"
MEADOW_PASS_UNIFORMS
MEADOW_COUNT_SHADED
#include "fog.glsl"
#include "lighting.glsl"
#include "sky.glsl"

in vec2 v_ndc;
out vec4 frag;

void main() {
  if (count_shaded != 0 && pass_mirror == 0) atomicCounterIncrement(shaded_fragments);
  // The point on the far plane (depth 0) under this pixel, kilometres out: the ray towards it
  // from a camera kilometres from the origin keeps its direction in float, where one to the
  // near plane (depth 1, 0.1 m away) would not. (The view's own: the mirror's sees from the eye
  // mirrored under the water, its rays as they leave the water.)
  vec4 far = pass_inv_view_proj * vec4(v_ndc, 0.0, 1.0);
  vec3 dir = normalize(far.xyz / far.w - pass_eye);
  vec3 color = sky_light(dir, -1.0, true);
  if (fog_density > 0.0) {
    // A ray to the sky crosses fog over fog_sky_distance metres, thinning with height as it climbs.
    float reach = fog_sky_distance;
    float from = pass_mirror != 0 ? reflection_height : pass_eye.y;
    float amount = fog_amount_from(from, reach, from + dir.y * reach);
    color = mix(color, fog_color_towards(dir), amount);
  }
  // The cube faces hold the sky's light (rendered with Blender's Standard view: radiance, clipped
  // at 1), so it takes the same tone curve as everything else, as in Blender's Filmic view. The
  // mirror's view keeps linear light: the water it is read on takes the curve.
  frag = pass_mirror != 0 ? vec4(color, 1.0) : vec4(tonemap(color * exposure), 1.0);
}
