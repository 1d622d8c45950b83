// A snow flake: a soft disc.
in vec2 v_quad;
in vec3 v_color;
in float v_alpha;
out vec4 frag;

void main() {
  float a = smoothstep(1.0, 0.35, length(v_quad));
  frag = vec4(v_color, a * v_alpha);
}
