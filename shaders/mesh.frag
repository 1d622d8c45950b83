// Blinn-Phong in linear light: a sun and coloured point lights with a smooth range falloff,
// squared-exponential fog. The framebuffer converts to sRGB.
// In solid mode a depth prepass (depth_opaque.frag, depth_cutout.frag) has decided what is
// visible, alpha cutout included, and this pass runs with depth test EQUAL. There is no
// discard here, so the test runs before the shader (early fragment tests): each visible
// fragment is shaded once, and nothing hidden.
// Light intensities are Blender's: a sun's strength is irradiance, so a white diffuse surface
// facing it has radiance strength / pi; a point light's intensity is its irradiance at 1 m.
layout(early_fragment_tests) in;
MEADOW_FRAME_UNIFORMS
MEADOW_MATERIAL_UNIFORMS  // emissive_spec: rgb emissive, w specular strength
MEADOW_COUNT_SHADED

in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
out vec4 frag;

// A filmic curve (Narkowicz's fit of ACES): sunlight of a few times the display's white
// rolls off instead of clipping. The framebuffer then encodes sRGB.
const float kInvPi = 0.31830989;

vec3 tonemap(vec3 x) {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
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

  vec3 color = ambient.rgb * base.rgb;
  if (sun_dir.w > 0.0) {
    vec3 l = normalize(-sun_dir.xyz);
    float ndl = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), shininess) : 0.0;
    color += sun_color.rgb * kInvPi * (base.rgb * ndl + spec_strength * spec);
  }
  for (int i = 0; i < counts.x; ++i) {
    vec3 d = point_pos[i].xyz - v_world;
    float r = length(d);
    float range = point_pos[i].w;
    // Inverse-square, windowed so it reaches exactly zero at the light's range.
    float x = r / range;
    float window = clamp(1.0 - x * x * x * x, 0.0, 1.0);
    float atten = window * window / (1.0 + r * r);
    vec3 l = d / max(r, 1e-4);
    float ndl = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), shininess) : 0.0;
    color += point_color[i].rgb * kInvPi * atten * (base.rgb * ndl + spec_strength * spec);
  }
  color += emissive_spec.rgb;
  if (fog.w > 0.0) {
    float f = exp(-pow(dist * fog.w, 2.0));
    color = mix(fog.rgb, color, clamp(f, 0.0, 1.0));
  }
  frag = vec4(tonemap(color), mode == MEADOW_ALPHA_BLEND ? base.a : 1.0);
}
