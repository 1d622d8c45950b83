// Level mirrors (a lake): the reflection pass's view of the world above them (passes/
// reflection.h), read where mesh.frag shades their surface, and the small waves that break it
// up: wind waves travelling downwind, and in rain the rings of falling drops.
#ifndef MEADOW_WATER_GLSL
#define MEADOW_WATER_GLSL
#include "frame.glsl"
#include "lighting.glsl"
layout(binding = MEADOW_TEX_REFLECTION) uniform sampler2D u_reflection;  // linear light

// Whether a surface is water (a mirror of runtime/reflectors.h): opaque, glossy, facing up.
bool is_water(float shininess, int alpha_mode, vec3 n) {
  return shininess >= MEADOW_MIRROR_SHININESS && alpha_mode == MEADOW_ALPHA_OPAQUE && n.y > 0.95;
}

// Whether water at `world` lies on the mirror the reflection pass drew: at its height (the
// pass's own view draws no mirror: it clips it away).
bool on_mirror(vec3 world) {
  return reflection_on != 0 && abs(world.y - reflection_height) < 0.05;
}

float water_hash(vec2 cell) {
  return fract(sin(dot(cell, vec2(127.1, 311.7))) * 43758.5453);
}

// The surface's slope (dh/dx, dh/dz) at `xz`: four deep-water waves (speed from their length)
// across the wind, steeper as it blows, and, while it rains, a ring spreading from a drop in
// each 0.6 m cell, fading as it grows.
vec2 water_slope(vec2 xz) {
  vec2 wind = length(wind_direction) > 0.0 ? normalize(wind_direction) : vec2(0.8, 0.6);
  const vec4 angle = vec4(0.0, 0.55, -0.7, 1.2);
  const vec4 length_m = vec4(2.3, 1.3, 0.8, 0.45);
  const vec4 steepness = vec4(0.011, 0.008, 0.006, 0.0045);
  vec2 slope = vec2(0.0);
  float rough = 0.35 + 0.65 * clamp(wind_strength, 0.0, 2.0);
  for (int i = 0; i < 4; ++i) {
    float c = cos(angle[i]), s = sin(angle[i]);
    vec2 dir = vec2(c * wind.x - s * wind.y, s * wind.x + c * wind.y);
    float k = 6.2831853 / length_m[i];
    float omega = sqrt(9.81 * k);
    slope += dir * (steepness[i] * rough * cos(k * dot(dir, xz) - omega * time + float(i) * 1.7));
  }
  if (wetness > 0.0) {
    const float cell = 0.6, period = 1.3;
    vec2 id = floor(xz / cell);
    float h = water_hash(id);
    vec2 centre = (id + 0.5 + 0.5 * (vec2(h, fract(h * 7.31)) - 0.5)) * cell;
    float age = fract(time / period + h);
    vec2 d = xz - centre;
    float r = length(d), front = r - age * 0.22;
    float ring = cos(front * 90.0) * exp(-front * front * 900.0) * (1.0 - age);
    slope += (r > 1e-4 ? d / r : vec2(0.0)) * ring * 0.35 * wetness;
  }
  return slope;
}

// The surface's normal, from its slope.
vec3 water_normal(vec2 xz) {
  vec2 s = water_slope(xz);
  return normalize(vec3(-s.x, 1.0, -s.y));
}

// What the key light gives water, per unit of irradiance / pi: blinn_phong's diffuse, and the
// specular lobe as Blender's Principled BSDF has it, GGX with alpha = roughness^2 (Smith's
// shadowing, Schlick's Fresnel from F0 = 0.08 s). The water's lobe is narrow (roughness 0.1:
// alpha 0.01) but has a long tail, which the capped Blinn-Phong lobe of the same exponent lacked
// (from 60 m over the valley's corner, 8.5 degrees off the sun's mirror direction, the lake gained
// a little; Cycles's nearly white lake there is mostly the sky's glow round the sun, which the
// 8-bit day sky faces clip: docs/rendering.md, "The lake from above").
vec3 water_sun(vec3 base, vec3 n, vec3 l, vec3 v, float shininess, float spec_strength) {
  float ndl = max(dot(n, l), 0.0);
  if (ndl <= 0.0) return vec3(0.0);
  float ndv = max(dot(n, v), 1e-3);
  vec3 h = normalize(l + v);
  float ndh = max(dot(n, h), 0.0);
  float r = exporter_roughness(shininess);
  float alpha = max(r * r, 1e-3), a2 = alpha * alpha;
  float d = ndh * ndh * (a2 - 1.0) + 1.0;
  float distribution = a2 / (3.14159265 * d * d);
  float g1l = 2.0 * ndl / (ndl + sqrt(a2 + (1.0 - a2) * ndl * ndl));
  float g1v = 2.0 * ndv / (ndv + sqrt(a2 + (1.0 - a2) * ndv * ndv));
  float f0 = 0.08 * min(spec_strength, 1.0);
  float fresnel = f0 + (1.0 - f0) * pow(1.0 - max(dot(v, h), 0.0), 5.0);
  // The BRDF times n.l, times pi (irradiance / pi is what the caller multiplies by).
  float specular = 3.14159265 * distribution * g1l * g1v * fresnel / (4.0 * ndv);
  float diffuse = principled_diffuse(ndl, ndv, max(dot(l, h), 0.0), shininess);
  return ndl * base * diffuse + vec3(specular);
}

// What the mirror shows at `world` (on it) along the reflection of the view `v` off `n`, the
// waves' normal: the reflection pass's pixel the flat water would show, moved to where the
// bent ray meets the world some 20 m out (a ray along the flat reflection lands on the pixel
// itself, whatever that distance), blurred as much as the water's roughness spreads the
// lobe; weighted by Schlick's Fresnel term of Blender's specular (F0 = 0.08 s).
vec3 planar_reflection(vec3 world, vec3 n, vec3 v, float shininess, float spec_strength) {
  vec3 r = reflect(-v, n);
  vec3 mirrored = vec3(r.x, -r.y, r.z);  // the bent ray, seen in the mirror's view
  vec4 clip = view_proj * vec4(world + mirrored * 20.0, 1.0);
  vec2 uv = clamp((clip.xy / clip.w * 0.5 + 0.5) * reflection_uv.xy + reflection_uv.zw, vec2(0.0), reflection_uv_max);
  float alpha = exporter_roughness(shininess);
  alpha *= alpha;  // the lobe's width, in radians
  float lod = clamp(log2(max(alpha / (2.0 * pixel_angle), 1.0)), 0.0, reflection_lods - 1.0);
  vec3 seen = textureLod(u_reflection, uv, lod).rgb;
  float f0 = 0.08 * min(spec_strength, 1.0);
  float fresnel = f0 + (1.0 - f0) * pow(1.0 - max(dot(n, v), 0.0), 5.0);
  return seen * fresnel;
}

#endif
