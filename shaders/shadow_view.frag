// The M view: a cascade's depths as grey (near the light dark, far light), framed.
layout(binding = MEADOW_TEX_SHADOW_VIEW) uniform sampler2DArray u_depths;
in vec2 v_uv;
flat in int v_cascade;
out vec4 frag;
void main() {
  float d = texture(u_depths, vec3(v_uv, float(v_cascade))).r;
  vec2 edge = min(v_uv, 1.0 - v_uv);
  float frame = min(edge.x, edge.y) < 0.006 ? 1.0 : 0.0;
  frag = vec4(mix(vec3(d), vec3(1.0, 0.8, 0.2), frame), 1.0);
}
