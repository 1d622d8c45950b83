// The M view: the cascades' depth maps side by side along the bottom of the screen, one
// instance per cascade.
out vec2 v_uv;
flat out int v_cascade;
uniform float u_aspect;  // width / height of the frame
void main() {
  const vec2 corners[6] = vec2[](vec2(0, 0), vec2(1, 0), vec2(1, 1), vec2(0, 0), vec2(1, 1), vec2(0, 1));
  vec2 corner = corners[gl_VertexID];
  float w = 2.0 / float(MEADOW_CASCADES);
  float h = min(w * u_aspect, 2.0);
  v_uv = corner;
  v_cascade = gl_InstanceID;
  gl_Position = vec4(-1.0 + (float(gl_InstanceID) + corner.x) * w, -1.0 + corner.y * h, 0.0, 1.0);
}
