// The channel: white-hot at its core, blue-violet at its edges, added over the scene.
#include "frame.glsl"
#include "lighting.glsl"
in vec2 v_across_glow;
out vec4 frag;
void main() {
  float x = abs(v_across_glow.x);
  float core = smoothstep(0.45, 0.0, x), halo = smoothstep(1.0, 0.2, x);
  vec3 c = vec3(4.0, 4.2, 5.0) * core + vec3(0.6, 0.7, 1.6) * halo;
  frag = vec4(tonemap(c * v_across_glow.y * exposure), 1.0);
}
