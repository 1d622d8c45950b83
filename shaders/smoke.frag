// A particle of smoke (a soft, uneven puff) or fire (a glow), premultiplied: smoke covers what
// lies behind it by its alpha, fire adds its light. Soft: it fades where it meets the scene
// (the frame's depth, copied), so a puff crossing a roof or the ground shows no hard line.
#include "frame.glsl"

in vec2 v_quad;
in vec3 v_color;
in float v_alpha;
in float v_distance;
in float v_soft;
flat in int v_added;
flat in float v_seed;
out vec4 frag;

layout(binding = MEADOW_TEX_SCENE_DEPTH) uniform sampler2D u_scene_depth;

// How far (m) the scene lies behind this pixel: the frame's depth turned back into a point.
float scene_distance() {
  float depth = texelFetch(u_scene_depth, ivec2(gl_FragCoord.xy), 0).r;
  if (depth <= 0.0) return 1e9;  // the sky (reversed depth: 0 is the far plane)
  vec2 ndc = gl_FragCoord.xy / vec2(textureSize(u_scene_depth, 0)) * 2.0 - 1.0;
  vec4 p = inv_view_proj * vec4(ndc, depth, 1.0);
  return length(p.xyz / p.w - camera_pos);
}

void main() {
  float r = length(v_quad);
  if (r >= 1.0) discard;
  float a;
  if (v_added != 0) {
    a = (1.0 - r) * (1.0 - r);
  } else {
    // Lumpy: a few overlapping lobes, each puff its own.
    float lumps = 0.5 + 0.5 * sin(v_quad.x * 3.1 + v_seed) * sin(v_quad.y * 2.7 + v_seed * 1.7);
    a = smoothstep(1.0, 0.15, r) * (0.65 + 0.35 * lumps);
  }
  a *= v_alpha * clamp((scene_distance() - v_distance) / v_soft, 0.0, 1.0);
  if (a <= 1.0 / 512.0) discard;
  frag = v_added != 0 ? vec4(v_color * a, 0.0) : vec4(v_color * a, a);
}
