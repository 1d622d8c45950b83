// The sky's light along a direction (frame block: has_day_sky, has_night_sky, night, sun_*,
// overcast, haze_inv_distance): the scene's day and night cubemaps cross-faded by the night
// factor, or a gradient when the scene has none, greyed under rain clouds. The sky pass draws
// it; lit surfaces fade into it with distance (aerial perspective), so far mountains take the
// colour of the sky behind them.
#ifndef MEADOW_SKY_GLSL
#define MEADOW_SKY_GLSL
#include "frame.glsl"
#include "lighting.glsl"
layout(binding = MEADOW_TEX_SKY_DAY) uniform samplerCube u_sky_day;
layout(binding = MEADOW_TEX_SKY_NIGHT) uniform samplerCube u_sky_night;

// `lod` >= 0 reads that mip of the cubemaps, a blurred sky (haze over distant land has no stars or
// sharp edges); < 0 the mip the pixel's footprint picks. `disc`: the gradient sky draws the sun.
vec3 sky_light(vec3 dir, float lod, bool disc) {
  float up = clamp(dir.y, -1.0, 1.0);
  vec3 day_col = has_day_sky != 0 ? (lod < 0.0 ? texture(u_sky_day, dir) : textureLod(u_sky_day, dir, lod)).rgb
                               : mix(vec3(0.78, 0.85, 0.92), vec3(0.25, 0.47, 0.85), pow(max(up, 0.0), 0.6));
  vec3 night_col = has_night_sky != 0 ? (lod < 0.0 ? texture(u_sky_night, dir) : textureLod(u_sky_night, dir, lod)).rgb
                                 : mix(vec3(0.02, 0.025, 0.05), vec3(0.004, 0.006, 0.02), max(up, 0.0));
  if (up < 0.0 && has_day_sky == 0) day_col = mix(day_col, vec3(0.35, 0.38, 0.36), min(-up * 4.0, 1.0));
  // The gradients are colours as they should look: the light that shows them so.
  if (has_day_sky == 0) day_col = untonemap(day_col);
  if (has_night_sky == 0) night_col = untonemap(night_col);
  // The night sky's stars come out late in the change, once the day sky has dimmed.
  vec3 color = mix(day_col, night_col, night * night);
  if (disc && sun_up != 0 && has_day_sky == 0) {
    float c = dot(dir, normalize(-sun_dir));
    color += sun_color * 0.25 * smoothstep(0.9993, 0.9998, c);
  }
  // Under rain clouds the sky turns a soft grey, brightest at the horizon, keeping some of its own
  // colour, and the sun's disc is gone.
  if (overcast > 0.0) {
    float grey = dot(color, vec3(0.2126, 0.7152, 0.0722));
    vec3 cloud = vec3(grey) * mix(0.95, 0.7, max(up, 0.0)) * vec3(0.97, 1.0, 1.03);
    color = mix(color, cloud, overcast * 0.85);
  }
  // A lightning flash lights the clouds from within, most towards the bolt.
  if (flash > 0.0) color += flash_color * (flash * overcast * (0.2 + 0.5 * max(dot(dir, -flash_direction), 0.0)));
  return color;
}

// Aerial perspective: how much of the sky's light stands between the eye and a surface `dist`
// metres away (haze_inv_distance: 1 / the distance at which the air hides 63% of a surface; 0 none).
float haze_amount(float dist) {
  return 1.0 - exp(-dist * haze_inv_distance);
}

#endif
