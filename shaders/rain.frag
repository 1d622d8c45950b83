// A rain streak (soft across, tapering at both ends) or a splash (a soft ring).
in vec2 v_quad;
in vec3 v_color;
in float v_alpha;
flat in int v_splash;
out vec4 frag;

void main() {
  float a;
  if (v_splash != 0) {
    float r = length(v_quad);
    a = smoothstep(1.0, 0.75, r) * smoothstep(0.35, 0.7, r);
  } else {
    float across = 1.0 - v_quad.x * v_quad.x;
    float along = smoothstep(0.0, 0.2, v_quad.y) * smoothstep(1.0, 0.6, v_quad.y);
    a = across * along;
  }
  frag = vec4(v_color, a * v_alpha);
}
