// The interface between the viewer's C++ and its GLSL: attribute locations, binding points.
// Only #defines, so the same text is valid C++ and GLSL; the build prepends it to every shader.
#ifndef MEADOW_SHADER_INTERFACE_H
#define MEADOW_SHADER_INTERFACE_H

// Vertex attributes (per vertex).
#define MEADOW_ATTR_POSITION 0
#define MEADOW_ATTR_NORMAL 1
#define MEADOW_ATTR_UV 2
// Per-instance attributes (divisor 1): a 3x4 transform in three rows, and the batch index.
#define MEADOW_ATTR_XFORM0 3
#define MEADOW_ATTR_XFORM1 4
#define MEADOW_ATTR_XFORM2 5
#define MEADOW_ATTR_BATCH 6
#define MEADOW_ATTR_WIND 7

// What mesh.vert hands on, matched by location: to mesh.frag and the depth passes' fragment
// shaders, or through mesh_edges.geom (wireframe and points), which adds the corner's
// barycentric coordinates.
#define MEADOW_VARY_WORLD 0
#define MEADOW_VARY_NORMAL 1
#define MEADOW_VARY_UV 2
#define MEADOW_VARY_CANOPY 3
#define MEADOW_VARY_CORNER 4

// Buffer binding points.
#define MEADOW_UBO_FRAME 0
#define MEADOW_UBO_MATERIAL 1
#define MEADOW_UBO_PASS 2
#define MEADOW_SSBO_BATCHES 0

// Atomic counter bindings.
#define MEADOW_ATOMIC_SHADED 0

// Texture units.
#define MEADOW_TEX_BASE 0
#define MEADOW_TEX_SKY_DAY 1
#define MEADOW_TEX_SKY_NIGHT 2
#define MEADOW_TEX_SHADOW 3       // the cascades, compared (sampler2DArrayShadow)
#define MEADOW_TEX_SHADOW_VIEW 4  // the same depths, read as values (the M view)
#define MEADOW_TEX_SKY_OCCLUDER 5  // the sky occluder, compared (sampler2DShadow)
#define MEADOW_TEX_SKY_HEIGHTS 6   // the same depths, read as values
#define MEADOW_TEX_FOREST_SHADE 7  // the sky the forest's crowns leave open (runtime/canopy.h)

#define MEADOW_CASCADES 3

#define MEADOW_MAX_POINT_LIGHTS 8

// Alpha modes (pack::AlphaMode).
#define MEADOW_ALPHA_OPAQUE 0
#define MEADOW_ALPHA_CUTOUT 1
#define MEADOW_ALPHA_BLEND 2

// The per-frame uniform block, std140, declared once: MEADOW_FRAME_FIELDS lists its members,
// and each side expands the list with its own field macros (GLSL below, C++ in renderer.h, as
// meadow::view::FrameUniforms with glm types). Every member is a vec4 or a mat4, so std140 adds
// no padding and the two layouts agree by construction; the viewer still checks the block's
// size against the driver's at start-up.
//   camera_pos.w   time in seconds
//   sun_dir        direction sunlight travels; w 1 when the sun is up
//   sun_color      linear rgb times intensity
//   ambient        rgb; w night factor 0..1
//   fog            rgb; w density (0: off)
//   point_pos[i]   xyz; w range.   point_color[i]: rgb times intensity
//   counts         x point lights on, y sky has a day cubemap, z has a night cubemap,
//                  w 1 when the lighting and sky shaders count the fragments they shade
//   wind           xy direction over the ground (unit), z strength (0 calm), w unused
//   camera_forward xyz the camera's view direction; w how far from the camera trees cast sun
//                  shadows (m), 0 when sun shadows are not drawn
//   shadow_matrix  world to each cascade's shadow map: xy texture coordinates, z depth (0..1)
//   shadow_splits  xyz view depth where each cascade ends; w the blend band, as a fraction of
//                  the cascade's far end
//   shadow_texel   xyz world size of a texel of each cascade; w 1 / map size
//   fog_params     x height falloff (1/m; 0 none), y height of the fog's base, z in-scattering
//                  towards the sun, w distance the sky's fog is reckoned over (m)
//   weather        x wetness 0..1, y exposure, z 1 when the sky occluder is drawn, w the view's
//                  angle per pixel (radians), for things drawn about a pixel wide
//   sky_matrix     world to the sky occluder's map (a depth map of roofs and ground from above)
//   rain           x drops drawn, y fall speed (m/s), z radius around the camera (m), w seed
//   sky            x overcast 0..1 (rain greys the sky), y half the side of the sky occluder's
//                  square (m), z 1 / the haze distance (aerial perspective; 0 none), w unused
//   sky_sh[9]      the sky's light on a surface by its normal: spherical-harmonic coefficients
//                  of irradiance / pi (runtime/sky_light.h), rgb
//   ground         rgb light the ground reflects up; w 1 when sky_sh holds the sky's light
//                  (else surfaces take ambient.rgb)
//   forest         xy world x, z of the forest shade's corner, zw one over its extent in x, z
//                  (m); all 0 without a forest
//   rain_volume    x height of the sky occluder's top (m), y its depth range (m), z height of the
//                  column drops fall through around the camera (m), w streak length (s of fall)
#define MEADOW_FRAME_FIELDS(FIELD, ARRAY) \
  FIELD(mat4, view_proj) \
  FIELD(mat4, inv_view_proj) \
  FIELD(vec4, camera_pos) \
  FIELD(vec4, sun_dir) \
  FIELD(vec4, sun_color) \
  FIELD(vec4, ambient) \
  FIELD(vec4, fog) \
  ARRAY(vec4, point_pos, MEADOW_MAX_POINT_LIGHTS) \
  ARRAY(vec4, point_color, MEADOW_MAX_POINT_LIGHTS) \
  FIELD(ivec4, counts) \
  FIELD(vec4, wind) \
  FIELD(vec4, camera_forward) \
  ARRAY(mat4, shadow_matrix, MEADOW_CASCADES) \
  FIELD(vec4, shadow_splits) \
  FIELD(vec4, shadow_texel) \
  FIELD(vec4, fog_params) \
  FIELD(vec4, weather) \
  FIELD(mat4, sky_matrix) \
  FIELD(vec4, rain) \
  FIELD(vec4, rain_volume) \
  FIELD(vec4, sky) \
  ARRAY(vec4, sky_sh, 9) \
  FIELD(vec4, ground) \
  FIELD(vec4, forest)

#define MEADOW_GLSL_FIELD(type, name) type name;
#define MEADOW_GLSL_ARRAY(type, name, n) type name[n];
#define MEADOW_FRAME_UNIFORMS \
  layout(std140, binding = MEADOW_UBO_FRAME) uniform Frame { \
    MEADOW_FRAME_FIELDS(MEADOW_GLSL_FIELD, MEADOW_GLSL_ARRAY) \
  };

// What changes between the views of one frame (the camera, each shadow cascade, the rain
// occluder): one slot of a buffer per view, bound before its passes. mesh.vert projects with it,
// so the depth passes of every view run the same vertex code (wind included).
#define MEADOW_PASS_UNIFORMS \
  layout(std140, binding = MEADOW_UBO_PASS) uniform Pass { \
    mat4 pass_view_proj; \
  };

// A material, std140; C++ mirrors it as MaterialUniforms in renderer.cpp.
//   params         x shininess, y alpha cutoff, z alpha mode, w 1 when textured
#define MEADOW_MATERIAL_UNIFORMS \
  layout(std140, binding = MEADOW_UBO_MATERIAL) uniform Material { \
    vec4 base_color; \
    vec4 emissive_spec; \
    vec4 params; \
  }; \
  layout(binding = MEADOW_TEX_BASE) uniform sampler2D u_base;

// Counts a shaded fragment when the frame asks for it (counts.w). With early fragment tests
// a fragment that fails the depth test never runs the shader, so this counts shading work.
#define MEADOW_COUNT_SHADED \
  layout(binding = MEADOW_ATOMIC_SHADED, offset = 0) uniform atomic_uint shaded_fragments;

#endif
