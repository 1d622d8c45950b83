// Every mesh: static batches, tree instances, the balloon. Positions and UVs arrive quantized;
// the batch table says how to expand them. Each instance brings its own transform.
#include "frame.glsl"
MEADOW_PASS_UNIFORMS
#include "wind.glsl"

MEADOW_BATCH_TABLE

layout(location = MEADOW_ATTR_POSITION) in vec3 a_position;
layout(location = MEADOW_ATTR_NORMAL) in vec2 a_normal;
layout(location = MEADOW_ATTR_UV) in vec2 a_uv;
layout(location = MEADOW_ATTR_XFORM0) in vec4 a_xform0;
layout(location = MEADOW_ATTR_XFORM1) in vec4 a_xform1;
layout(location = MEADOW_ATTR_XFORM2) in vec4 a_xform2;
layout(location = MEADOW_ATTR_BATCH) in uint a_batch;
layout(location = MEADOW_ATTR_WIND) in vec2 a_wind;  // phase, strength

// The depth prepass and the shading pass run this same code; invariance makes their depths
// bit-identical, which the shading pass's EQUAL test needs.
invariant gl_Position;

layout(location = MEADOW_VARY_WORLD) out vec3 v_world;
layout(location = MEADOW_VARY_NORMAL) out vec3 v_normal;
layout(location = MEADOW_VARY_UV) out vec2 v_uv;
layout(location = MEADOW_VARY_CANOPY) out float v_canopy;  // how open a leaf is in its tree's crown, 0 .. 1 (1 for anything else)

// Leaves deep in a crown see little sky (and sun, where the shadow maps do not shade them:
// mesh.frag) through the leaves around them, and in a forest even a crown's outside is shaded
// by its neighbours. The crown's box stands for its shape: out from the trunk's axis and up from
// the crown's bottom both open a leaf, the height a little more: 0 at the bottom's centre, about
// 0.2 at the heart, 0.45 at the top's centre, 0.6 at the rim half way up, 0.8 at its top and 0.95
// at the box's upper corners. (Weights chosen against Blender's render of the default scene,
// whose forest Cycles shades this deep, when the term darkened the sun everywhere too; with the
// sun left to the shadow maps, a floor of 0 or 0.30 for the sky's share instead of mesh.frag's
// 0.15 moved the figure by under 0.001.)
// A trunk standing in the crown hands on its height in the box instead (less
// MEADOW_TRUNK_CANOPY): that is linear in the vertex, so it interpolates exactly along a trunk's
// few long triangles, and mesh.frag's crown_openness finishes it per pixel.
float canopy_openness(BatchData b, vec3 local) {
  if (b.is_crown == 0) return 1.0;
  vec3 c = (local - b.canopy_center.xyz) * b.canopy_inv_extent.xyx;
  if (b.is_crown == MEADOW_CROWN_TRUNK) return min(c.y, 8.0) - MEADOW_TRUNK_CANOPY;  // < 0 whatever the height
  return clamp(0.35 * length(c.xz) + 0.45 * (0.5 + 0.5 * c.y), 0.0, 1.0);
}

vec3 oct_decode(vec2 e) {
  vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
  if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  return normalize(n);
}

void main() {
  BatchData b = batches[a_batch];
  // precise: no fused multiply-add here, so that a vertex two tiles share decodes to the same
  // float in both (the cooker stores it alike) and no pinhole opens along their edge.
  precise vec3 decoded = b.quant_offset + b.quant_scale * a_position;
  vec4 p = vec4(decoded, 1.0);
  vec3 world = vec3(dot(a_xform0, p), dot(a_xform1, p), dot(a_xform2, p));
  if (a_wind.y > 0.0) world += wind_offset(p.xyz, a_wind.x, a_wind.y);
  mat3 m = mat3(a_xform0.xyz, a_xform1.xyz, a_xform2.xyz);  // rows, as columns: the transpose
  // Transforms are rotations with near-uniform scale: the transpose of the inverse-transpose
  // is the matrix itself, so normals use the same rows.
  v_normal = normalize(oct_decode(a_normal) * m);
  v_world = world;
  v_canopy = canopy_openness(b, p.xyz);
  v_uv = b.uv_offset + b.uv_scale * a_uv;
  gl_Position = pass_view_proj * vec4(world, 1.0);
  // The mirror's view keeps what lies above the water (used only where the pass clips).
  gl_ClipDistance[0] = dot(pass_clip_plane, vec4(world, 1.0));
}
