// Light shared by the shaders that light things (meshes, rain): Blender's units and the tone
// curve. A sun's strength is irradiance, so a white diffuse surface facing it has radiance
// strength / pi; a point light's intensity is its irradiance at 1 m.
#ifndef MEADOW_LIGHTING_GLSL
#define MEADOW_LIGHTING_GLSL
#include "frame.glsl"
const float kInvPi = 0.31830989;

// The tone curve: a fit of Blender's Filmic view (base contrast), the look the artist judges the
// scene by in Blender. Per channel, in stops around middle grey: 0.18 maps to half the display
// range, scene white (1.0) to 0.8, and highlights roll off smoothly towards 1 some six stops up
// instead of clipping. Filmic's output is display-encoded; the framebuffer encodes sRGB, so the
// curve's value is decoded here.
vec3 tonemap(vec3 x) {
  vec3 stops = log2(max(x, vec3(1e-6)) / 0.18);
  vec3 display = 0.5 + 0.5 * tanh(0.28 * stops);
  return mix(display / 12.92, pow((display + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), display));
}

// The light that tonemap() turns into `shown` (linear, as the framebuffer takes it): for colours
// chosen as they should look on screen (the fallback sky gradient), so that they look so.
vec3 untonemap(vec3 shown) {
  vec3 display = mix(shown * 12.92, 1.055 * pow(shown, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), shown));
  return 0.18 * exp2(atanh(clamp(2.0 * display - 1.0, -0.999, 0.999)) / 0.28);
}

// A point light's falloff at distance r: inverse-square, windowed so it reaches exactly zero at
// the light's range.
float point_attenuation(float r, float range) {
  float x = r / range;
  float window = clamp(1.0 - x * x * x * x, 0.0, 1.0);
  return window * window / (1.0 + r * r);
}

// Blender's roughness r from the exponent its OBJ exporter wrote for it: Ns = 1000 (1 - r)^2.
float exporter_roughness(float shininess) {
  return 1.0 - sqrt(clamp(shininess / 1000.0, 0.0, 1.0));
}

// The diffuse part of Blender's Principled BSDF (Blender 3.x, the renderer of the reference) over
// Lambert's: Burley's, whose rough surfaces reflect more back towards the light at grazing
// angles. Seen head-on it is Lambert's within a few per cent; a rough meadow seen across the
// valley with the sun behind the viewer is a third brighter.
float principled_diffuse(float nl, float nv, float lh, float shininess) {
  float roughness = exporter_roughness(shininess);
  float fl = pow(1.0 - nl, 5.0), fv = pow(1.0 - nv, 5.0);
  float rr = 2.0 * roughness * lh * lh;
  return (1.0 - 0.5 * fl) * (1.0 - 0.5 * fv) + rr * (fl + fv + fl * fv * (rr - 1.0));
}

// The same for light from all over the sky: principled_diffuse() averaged over light directions
// weighted by their cosine (the mean of (1 - n.l)^5 is 1/21, that of l is 2n/3, so (l.h)^2 is
// about (1 + 2 n.v / 3) / 2): within 2 % of the exact mean (sampled) from head-on to n.v = 0.1.
float principled_diffuse_ambient(float nv, float shininess) {
  float roughness = exporter_roughness(shininess);
  const float fl = 1.0 / 21.0;
  float fv = pow(1.0 - nv, 5.0);
  float rr = roughness * (1.0 + 2.0 * nv / 3.0);
  return (1.0 - 0.5 * fl) * (1.0 - 0.5 * fv) + rr * (fl + fv + fl * fv * (rr - 1.0));
}

// What a light arriving from `l` reflects towards `v`, per unit of irradiance/pi: Principled
// diffuse plus a Blinn-Phong lobe normalised for energy ((n + 8) / 8 keeps a rough surface's wide lobe
// from adding light it does not reflect; capped, since these materials' exponents stand for
// bumpy leaves and plaster, not polished ones), weighted by Schlick's Fresnel term: a quarter
// of the specular strength head-on, up to three quarters at grazing angles.
vec3 blinn_phong(vec3 base, vec3 n, vec3 l, vec3 v, float shininess, float spec_strength) {
  float ndl = max(dot(n, l), 0.0);
  if (ndl <= 0.0) return vec3(0.0);
  vec3 h = normalize(l + v);
  float fresnel = 0.25 + 0.5 * pow(1.0 - max(dot(v, h), 0.0), 5.0);
  float lobe = min((shininess + 8.0) / 8.0, 4.0) * pow(max(dot(n, h), 0.0), shininess);
  float diffuse = principled_diffuse(ndl, clamp(abs(dot(n, v)), 0.0, 1.0), max(dot(l, h), 0.0), shininess);
  return ndl * (base * diffuse + vec3(spec_strength * fresnel * lobe));
}

// The sky's and the ground's light on a surface facing n (frame block: sky_sh, ground), or the
// flat ambient colour for a scene without a sky.
vec3 ambient_light(vec3 n) {
  if (sky_light_valid == 0) return ambient;
  vec3 e = sky_sh[0].rgb * 0.282095 + sky_sh[1].rgb * (0.488603 * n.y) + sky_sh[2].rgb * (0.488603 * n.z) +
           sky_sh[3].rgb * (0.488603 * n.x) + sky_sh[4].rgb * (1.092548 * n.x * n.y) +
           sky_sh[5].rgb * (1.092548 * n.y * n.z) + sky_sh[6].rgb * (0.315392 * (3.0 * n.z * n.z - 1.0)) +
           sky_sh[7].rgb * (1.092548 * n.x * n.z) + sky_sh[8].rgb * (0.546274 * (n.x * n.x - n.y * n.y));
  return max(e, vec3(0.0)) + ground_bounce * clamp(0.5 - 0.5 * n.y, 0.0, 1.0);
}

#endif
