// Depth prepass, alpha-cutout materials (leaves, cards): the alpha test decides coverage, and
// only the depth of what survives is written. The shading pass then runs on exactly that.
MEADOW_MATERIAL_UNIFORMS

layout(location = MEADOW_VARY_UV) in vec2 v_uv;

void main() {
  float a = material.base_color.a;
  if (material.textured != 0) a *= texture(u_base, v_uv).a;
  if (a < material.alpha_cutoff) discard;
}
