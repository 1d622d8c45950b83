// A lamp's shadow map (passes/lamp_shadows.h): the distance from the lamp (the view's eye) over
// its range, as every face of its cube stores it, so that the shading compares one measure
// whichever face it reads. What lies within the lamp's own fixture (MEADOW_LAMP_FIXTURE: its
// glass, its cap, the top of its post) casts no shadow of it. MEADOW_CUTOUT: the alpha test of
// cutout materials (leaves cast leaf-shaped shadows).
MEADOW_PASS_UNIFORMS
MEADOW_MATERIAL_UNIFORMS

layout(location = MEADOW_VARY_WORLD) in vec3 v_world;
layout(location = MEADOW_VARY_UV) in vec2 v_uv;

void main() {
  float r = length(v_world - pass_eye);
  if (r < MEADOW_LAMP_FIXTURE) discard;
#ifdef MEADOW_CUTOUT
  float a = material.base_color.a;
  if (material.textured != 0) a *= texture(u_base, v_uv).a;
  if (a < material.alpha_cutoff) discard;
#endif
  gl_FragDepth = min(r / pass_lamp_range, 1.0);
}
