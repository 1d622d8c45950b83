// Wireframe and points (keys 1 and 2): each triangle of mesh.vert passes on unchanged, its
// corners tagged with their barycentric coordinates, from which mesh.frag (MEADOW_EDGES) tells
// how many pixels a fragment lies from the triangle's edges or corners. The triangles are
// filled, clipped and tested as in solid mode, so lines cost about what solid shading costs: drawing
// them as lines instead (polygon mode) sent the landscape's big tiles that cross the near plane
// across the whole frame as long lines, 2 M fragments for a 160x90 frame (202 s on llvmpipe).
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

layout(location = MEADOW_VARY_WORLD) in vec3 world_in[];
layout(location = MEADOW_VARY_NORMAL) in vec3 normal_in[];
layout(location = MEADOW_VARY_UV) in vec2 uv_in[];
layout(location = MEADOW_VARY_CANOPY) in float canopy_in[];

layout(location = MEADOW_VARY_WORLD) out vec3 v_world;
layout(location = MEADOW_VARY_NORMAL) out vec3 v_normal;
layout(location = MEADOW_VARY_UV) out vec2 v_uv;
layout(location = MEADOW_VARY_CANOPY) out float v_canopy;
// Perspective-correct, like every other varying: its rate of change per pixel (fwidth) then
// turns it into a distance in pixels wherever the triangle is, even where it crosses the near
// plane and its corners have no position on the screen.
layout(location = MEADOW_VARY_CORNER) out vec3 v_corner;

// gl_Position is passed on as it is; even so llvmpipe rasterizes the triangle to depths a little
// off those of the prepass, which has no geometry stage: renderer.cpp tests them a hair nearer.
invariant gl_Position;

void main() {
  for (int i = 0; i < 3; ++i) {
    gl_Position = gl_in[i].gl_Position;
    v_world = world_in[i];
    v_normal = normal_in[i];
    v_uv = uv_in[i];
    v_canopy = canopy_in[i];
    v_corner = vec3(i == 0, i == 1, i == 2);
    EmitVertex();
  }
  EndPrimitive();
}
