// Blinn-Phong in linear light: the key light (sun or moon) with cascaded shadows, coloured point
// lights with a smooth range falloff, emission, wet surfaces, height fog. The framebuffer
// converts to sRGB.
// In solid mode a depth prepass (depth_opaque.frag, depth_cutout.frag) has decided what is
// visible, alpha cutout included, and this pass runs with depth test EQUAL. There is no
// discard here, so the test runs before the shader (early fragment tests): each visible
// fragment is shaded once, and nothing hidden.
layout(early_fragment_tests) in;
MEADOW_FRAME_UNIFORMS
MEADOW_MATERIAL_UNIFORMS  // emissive_spec: rgb emissive, w specular strength
MEADOW_COUNT_SHADED
#include "lighting.glsl"
#include "shadows.glsl"
#include "fog.glsl"
layout(binding = MEADOW_TEX_RAIN_OCCLUDER) uniform sampler2D u_rain_occluder;

in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
out vec4 frag;

// How wet the surface is: the weather's wetness where rain reaches it (nothing above it in the
// rain occluder's map), more on faces turned to the sky.
float surface_wetness(vec3 n) {
  float w = weather.x;
  if (w <= 0.0) return 0.0;
  if (weather.z > 0.0) {
    vec4 q = rain_matrix * vec4(v_world, 1.0);
    vec2 uv = q.xy / q.w;
    if (all(greaterThan(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0)))) {
      float top = texture(u_rain_occluder, uv).r;  // depth of the first surface from above
      if (q.z / q.w > top + 0.002) return 0.0;       // something covers this point
    }
  }
  return w * mix(0.35, 1.0, clamp(n.y, 0.0, 1.0));
}

void main() {
  if (counts.w != 0) atomicCounterIncrement(shaded_fragments);
  vec4 base = base_color;
  if (params.w > 0.5) base *= texture(u_base, v_uv);
  int mode = int(params.z + 0.5);

  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;  // double-sided leaves and cards
  vec3 to_eye = camera_pos.xyz - v_world;
  float dist = length(to_eye);
  vec3 v = to_eye / max(dist, 1e-4);
  float shininess = max(params.x, 1.0);
  float spec_strength = emissive_spec.w;

  // Wet: darker (water fills the surface's pores) and glossier (a film of water on top).
  float wet = surface_wetness(n);
  base.rgb *= mix(1.0, 0.55, wet);
  shininess = mix(shininess, max(shininess, 64.0), wet);
  spec_strength = mix(spec_strength, max(spec_strength, 0.5), wet);

  vec3 color = ambient.rgb * base.rgb;
  if (sun_dir.w > 0.0) {
    vec3 l = normalize(-sun_dir.xyz);
    float ndl = max(dot(n, l), 0.0);
    if (ndl > 0.0) {
      vec3 h = normalize(l + v);
      float spec = pow(max(dot(n, h), 0.0), shininess);
      color += sun_color.rgb * kInvPi * sun_shadow(v_world, n, ndl) * (base.rgb * ndl + spec_strength * spec);
    }
  }
  for (int i = 0; i < counts.x; ++i) {
    vec3 d = point_pos[i].xyz - v_world;
    float r = length(d);
    float atten = point_attenuation(r, point_pos[i].w);
    vec3 l = d / max(r, 1e-4);
    float ndl = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), shininess) : 0.0;
    color += point_color[i].rgb * kInvPi * atten * (base.rgb * ndl + spec_strength * spec);
  }
  color += emissive_spec.rgb;
  color = mix(color, fog_color_towards(-v), fog_amount(dist, v_world.y));
  frag = vec4(tonemap(color * weather.y), mode == MEADOW_ALPHA_BLEND ? base.a : 1.0);
}
