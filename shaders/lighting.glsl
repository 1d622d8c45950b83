// Light shared by the shaders that light things (meshes, rain): Blender's units and the tone
// curve. A sun's strength is irradiance, so a white diffuse surface facing it has radiance
// strength / pi; a point light's intensity is its irradiance at 1 m.
const float kInvPi = 0.31830989;

// A filmic curve (Narkowicz's fit of ACES): sunlight of a few times the display's white rolls
// off instead of clipping. The framebuffer then encodes sRGB.
vec3 tonemap(vec3 x) {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

// A point light's falloff at distance r: inverse-square, windowed so it reaches exactly zero at
// the light's range.
float point_attenuation(float r, float range) {
  float x = r / range;
  float window = clamp(1.0 - x * x * x * x, 0.0, 1.0);
  return window * window / (1.0 + r * r);
}
