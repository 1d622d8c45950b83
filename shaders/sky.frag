// The sky: the scene's day and night cubemaps, cross-faded by the night factor, or a gradient
// when the scene has none; the sun's disc on top by day; fog at the horizon reckoned as the
// terrain's (fog.glsl), so the two meet without a line.
layout(early_fragment_tests) in;  // drawn last, at the far plane: only where nothing is
MEADOW_FRAME_UNIFORMS
MEADOW_COUNT_SHADED
#include "fog.glsl"
#include "lighting.glsl"
layout(binding = MEADOW_TEX_SKY_DAY) uniform samplerCube u_day;
layout(binding = MEADOW_TEX_SKY_NIGHT) uniform samplerCube u_night;

in vec2 v_ndc;
out vec4 frag;

void main() {
  if (counts.w != 0) atomicCounterIncrement(shaded_fragments);
  // The point on the far plane (depth 0) under this pixel, kilometres out: the ray towards it
  // from a camera kilometres from the origin keeps its direction in float, where one to the
  // near plane (depth 1, 0.1 m away) would not.
  vec4 far = inv_view_proj * vec4(v_ndc, 0.0, 1.0);
  vec3 dir = normalize(far.xyz / far.w - camera_pos.xyz);
  float night = ambient.w;
  float up = clamp(dir.y, -1.0, 1.0);
  vec3 day_col = counts.y != 0 ? texture(u_day, dir).rgb
                               : mix(vec3(0.78, 0.85, 0.92), vec3(0.25, 0.47, 0.85), pow(max(up, 0.0), 0.6));
  vec3 night_col = counts.z != 0 ? texture(u_night, dir).rgb
                                 : mix(vec3(0.02, 0.025, 0.05), vec3(0.004, 0.006, 0.02), max(up, 0.0));
  if (up < 0.0 && counts.y == 0) day_col = mix(day_col, vec3(0.35, 0.38, 0.36), min(-up * 4.0, 1.0));
  // The gradients are colours as they should look: the light that shows them so.
  if (counts.y == 0) day_col = untonemap(day_col);
  if (counts.z == 0) night_col = untonemap(night_col);
  // The night sky's stars come out late in the change, once the day sky has dimmed.
  vec3 color = mix(day_col, night_col, night * night);
  if (sun_dir.w > 0.0 && counts.y == 0) {
    float c = dot(dir, normalize(-sun_dir.xyz));
    color += sun_color.rgb * 0.25 * smoothstep(0.9993, 0.9998, c);
  }
  // Under rain clouds the sky turns a soft grey, brightest at the horizon, keeping some of its own
  // colour, and the sun's disc is gone.
  float overcast = sky.x;
  if (overcast > 0.0) {
    float grey = dot(color, vec3(0.2126, 0.7152, 0.0722));
    vec3 cloud = vec3(grey) * mix(0.95, 0.7, max(up, 0.0)) * vec3(0.97, 1.0, 1.03);
    color = mix(color, cloud, overcast * 0.85);
  }
  if (fog.w > 0.0) {
    // A ray to the sky crosses fog over fog_params.w metres, thinning with height as it climbs.
    float reach = fog_params.w;
    float amount = fog_amount(reach, camera_pos.y + dir.y * reach);
    color = mix(color, fog_color_towards(dir), amount);
  }
  // The cube faces hold the sky's light (rendered with Blender's Standard view: radiance, clipped
  // at 1), so it takes the same tone curve as everything else, as in Blender's Filmic view.
  frag = vec4(tonemap(color * weather.y), 1.0);
}
