// A full-screen triangle at the far plane, which is depth 0 (the camera's depth is reversed:
// near 1, far 0); the fragment shader turns it into view rays.
out vec2 v_ndc;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  v_ndc = p;
  gl_Position = vec4(p, 0.0, 1.0);
}
