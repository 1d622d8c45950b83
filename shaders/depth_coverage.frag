// Depth prepass, alpha-cutout materials, multisampled: alpha to coverage instead of the alpha
// test. The alpha is sharpened to about one pixel around the cutoff (its screen-space rate of
// change sets the width), so an edge gets partial coverage and the inside stays solid, at any
// distance and mip level.
MEADOW_MATERIAL_UNIFORMS

layout(location = MEADOW_VARY_UV) in vec2 v_uv;
layout(location = 0) out vec4 coverage;

void main() {
  float a = material.base_color.a;
  if (material.textured != 0) a *= texture(u_base, v_uv).a;
  // The width is capped at the cutoff, so a fully transparent texel never covers a sample,
  // even where a card seen edge-on squeezes its whole texture into one pixel.
  float width = clamp(fwidth(a), 1e-4, max(material.alpha_cutoff, 0.05));
  float edge = (a - material.alpha_cutoff) / width + 0.5;
  coverage = vec4(0.0, 0.0, 0.0, clamp(edge, 0.0, 1.0));
}
