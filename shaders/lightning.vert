// A lightning bolt's channel (passes/lightning.h): camera-facing quads the CPU makes of the
// bolt's segments, each corner with its place across the channel and its glow.
#include "frame.glsl"
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec2 a_across_glow;  // x: -1..1 across the channel; y: its glow
out vec2 v_across_glow;
void main() {
  v_across_glow = a_across_glow;
  gl_Position = view_proj * vec4(a_position, 1.0);
}
