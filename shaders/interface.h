// The interface between the viewer's C++ and its GLSL: attribute locations, binding points.
// Only #defines (and comments), so the same text is valid C++ and GLSL; the build prepends it
// to every shader.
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
#define MEADOW_TEX_REFLECTION 8    // the mirror's view (passes/reflection.h), linear light
#define MEADOW_TEX_LAMP_SHADOWS 9  // the lamps' cube maps, compared (samplerCubeArrayShadow)
#define MEADOW_TEX_SCENE_DEPTH 10  // a copy of the frame's depth, single-sampled (passes/smoke.h)

// Blinn-Phong exponents from which a level surface mirrors the world sharply (runtime/reflectors.h).
#define MEADOW_MIRROR_SHININESS 562.0

#define MEADOW_CASCADES 4

#define MEADOW_MAX_POINT_LIGHTS 8

// Lamps (point lights) that cast shadows at once (passes/lamp_shadows.h), and the metres about a
// lamp that are its own fixture (its glass, its cap, the top of its post): nothing nearer casts
// a shadow of it. Blender's lamps are spheres (the countryside's are 0.15 m across), whose light
// passes round a post thinner than they are; a point's would not.
#define MEADOW_LAMP_SHADOWS 4
#define MEADOW_LAMP_FIXTURE 0.5
// Smoke and fire (passes/smoke.h): the emitters one draw takes, and the particles each has.
#define MEADOW_MAX_EMITTERS 16
#define MEADOW_EMITTER_SLOTS 160
// The smoke program's uniforms: per emitter, position and kind (xyz, w), then rate and size (xy).
#define MEADOW_LOC_EMITTERS 0
#define MEADOW_LOC_EMITTER_COUNT (MEADOW_LOC_EMITTERS + 2 * MEADOW_MAX_EMITTERS)

// Alpha modes (pack::AlphaMode).
#define MEADOW_ALPHA_OPAQUE 0
#define MEADOW_ALPHA_CUTOUT 1
#define MEADOW_ALPHA_BLEND 2

// A batch's part in a tree's crown (runtime/canopy.h CrownPart; the batch table's is_crown).
#define MEADOW_CROWN_LEAVES 1
#define MEADOW_CROWN_TRUNK 2
// mesh.vert hands mesh.frag a trunk's height in its crown's box (-1 bottom .. 1 top) less this,
// a negative value that tells it from a leaf's openness (0 .. 1).
#define MEADOW_TRUNK_CANOPY 16.0

// The blocks C++ and GLSL share, each declared once: a list macro names its members as
// FIELD(type, name) and ARRAY(type, name, count), and each side expands the list with its own
// field macros (GLSL below; C++ in viewer/src/shader_blocks.h, as structs of glm types aligned
// as std140 aligns them, with static_asserts on their sizes and offsets). Types: float, int,
// vec2, vec3, vec4, mat4, and arrays of vec4, mat4 or a shared struct. A scalar after a vec3
// takes the vec3's fourth slot in both layouts, so nothing is packed by hand; flags are ints,
// 0 or 1. At start-up the viewer also asks the driver where it put every member
// (shader_blocks.cpp), and stops if that differs from C++.

// A point light of the frame.
#define MEADOW_POINT_LIGHT_FIELDS(FIELD, ARRAY) \
  FIELD(vec3, position) \
  FIELD(float, range)   /* m: the light reaches exactly zero there */ \
  FIELD(vec3, color)    /* linear rgb times intensity (irradiance at 1 m) */ \
  FIELD(int, shadow_map) /* its layer of the lamps' shadow maps; -1: it casts none */

// The per-frame uniform block, std140.
#define MEADOW_FRAME_FIELDS(FIELD, ARRAY) \
  FIELD(mat4, view_proj) \
  FIELD(mat4, inv_view_proj) \
  FIELD(vec3, camera_pos) \
  FIELD(float, time)                     /* s */ \
  FIELD(vec3, sun_dir)                   /* the direction sunlight (or moonlight) travels */ \
  FIELD(int, sun_up)                     /* the key light shines */ \
  FIELD(vec3, sun_color)                 /* linear rgb times intensity */ \
  FIELD(vec3, ambient)                   /* rgb, for surfaces when the sky's light is unknown */ \
  FIELD(float, night)                    /* 0 day .. 1 night */ \
  FIELD(vec3, fog_color) \
  FIELD(float, fog_density)              /* 0: no fog */ \
  ARRAY(PointLight, point_lights, MEADOW_MAX_POINT_LIGHTS) \
  FIELD(int, point_light_count)          /* how many of point_lights shine */ \
  FIELD(int, has_day_sky)                /* the scene's day cubemap has arrived */ \
  FIELD(int, has_night_sky)              /* and its night one */ \
  FIELD(int, count_shaded)               /* the lighting and sky shaders count what they shade */ \
  FIELD(vec2, wind_direction)            /* over the ground, unit */ \
  FIELD(float, wind_strength)            /* 0 calm */ \
  FIELD(vec3, camera_forward)            /* the camera's view direction */ \
  FIELD(float, tree_shadow_distance)     /* m out to which trees cast sun shadows; 0: none */ \
  ARRAY(mat4, shadow_matrix, MEADOW_CASCADES) /* world to each cascade's map: xy texture, z depth */ \
  FIELD(vec4, cascade_end)               /* the view depth where each cascade ends */ \
  FIELD(vec4, cascade_texel)             /* the world size of a texel of each cascade */ \
  FIELD(float, cascade_band)             /* the blend band, a fraction of a cascade's far end */ \
  FIELD(float, shadow_map_texel)         /* 1 / a cascade map's size in texels */ \
  FIELD(float, fog_falloff)              /* the fog's height falloff (1/m); 0 none */ \
  FIELD(float, fog_base)                 /* the height of the fog's base (m) */ \
  FIELD(float, fog_inscatter)            /* its in-scattering towards the sun */ \
  FIELD(float, fog_sky_distance)         /* m of fog a ray to the sky crosses */ \
  FIELD(float, wetness)                  /* 0..1 */ \
  FIELD(float, exposure) \
  FIELD(int, sky_occluder_drawn)         /* sky_matrix's map is drawn this frame */ \
  FIELD(float, pixel_angle)              /* radians a pixel, for things about a pixel wide */ \
  FIELD(mat4, sky_matrix)                /* world to the sky occluder's map: xy texture, z depth */ \
  FIELD(float, rain_drops)               /* how many drops are drawn */ \
  FIELD(float, rain_speed)               /* their fall speed (m/s) */ \
  FIELD(float, rain_radius)              /* m around the camera */ \
  FIELD(float, rain_seed) \
  FIELD(float, sky_occluder_top)         /* the height of the occluder's top (m) */ \
  FIELD(float, sky_occluder_range)       /* its depth range (m) */ \
  FIELD(float, rain_column)              /* the height of the column drops fall through (m) */ \
  FIELD(float, rain_streak)              /* a streak's length, in s of fall */ \
  FIELD(float, overcast)                 /* 0..1: rain greys the sky */ \
  FIELD(float, sky_occluder_half)        /* half the side of the occluder's square (m) */ \
  FIELD(float, haze_inv_distance)        /* 1 / the haze (aerial perspective) distance; 0 none */ \
  ARRAY(vec4, sky_sh, 9)                 /* rgb: the sky's light by a surface's normal, spherical */ \
                                         /* harmonics of irradiance / pi (runtime/sky_light.h) */ \
  FIELD(vec3, ground_bounce)             /* rgb light the ground reflects up */ \
  FIELD(int, sky_light_valid)            /* sky_sh holds the sky's light (else: ambient) */ \
  FIELD(vec2, forest_corner)             /* world x, z of the forest shade's corner */ \
  FIELD(vec2, forest_inv_extent)         /* one over its extent in x, z (1/m); 0 without a forest */ \
  FIELD(float, reflection_height)        /* the mirror's plane y (m) */ \
  FIELD(int, reflection_on)              /* the reflection pass drew the mirror at that height */ \
  FIELD(float, reflection_lods)          /* the reflection texture's mip levels */ \
  FIELD(vec4, reflection_uv)             /* the frame's [0, 1] coordinates to the reflection's: */ \
                                         /* xy scale, zw offset (it holds the mirror's part of it) */ \
  FIELD(vec2, reflection_uv_max)         /* the most of its texture that part takes */ \
  FIELD(float, snow_flakes)              /* how many flakes are drawn */ \
  FIELD(float, snow_speed)               /* their mean fall (m/s) */ \
  FIELD(float, snow_cover)               /* 0..1: how white what faces up and lies open has turned */ \
  FIELD(vec3, flash_direction)           /* the way a lightning flash's light travels */ \
  FIELD(float, flash)                    /* 0..1: how bright it is now; 0 none */ \
  FIELD(vec3, flash_color)               /* linear rgb times intensity at full brightness */ \
  FIELD(float, lamp_shadow_texel)        /* 1 / a lamp shadow map's side in texels */

// One view's slot of the per-view buffer, std140 (MEADOW_PASS_UNIFORMS below).
#define MEADOW_PASS_FIELDS(FIELD, ARRAY) \
  FIELD(mat4, pass_view_proj)            /* world to the view's clip space */ \
  FIELD(mat4, pass_inv_view_proj)        /* and back (the sky's rays) */ \
  FIELD(vec3, pass_eye)                  /* where the view is seen from (the mirror: the eye mirrored) */ \
  FIELD(int, pass_mirror)                /* 1: the lake's reflection (passes/reflection.h): clipped */ \
                                         /* at the water, linear light out, air reckoned from the water */ \
  FIELD(vec4, pass_clip_plane)           /* world plane kept: dot(plane, (p, 1)) >= 0, when clipping */ \
  FIELD(float, pass_lamp_range)          /* a lamp's shadow view: its range (m), which its depth */ \
                                         /* is the distance over; 0 for any other view */

// A material, std140 (GLSL reads it as material.*: the names would clash with the shaders' own).
#define MEADOW_MATERIAL_FIELDS(FIELD, ARRAY) \
  FIELD(vec4, base_color) \
  FIELD(vec3, emissive)                  /* rgb */ \
  FIELD(float, specular_strength) \
  FIELD(float, shininess) \
  FIELD(float, alpha_cutoff) \
  FIELD(int, alpha_mode)                 /* MEADOW_ALPHA_* */ \
  FIELD(int, textured)                   /* its base texture has a mip: sample it */

// Each batch's entry of mesh.vert's batch table, std430.
#define MEADOW_BATCH_FIELDS(FIELD, ARRAY) \
  FIELD(vec3, quant_offset)              /* a quantized position's dequantization */ \
  FIELD(vec3, quant_scale) \
  FIELD(vec2, uv_offset) \
  FIELD(vec2, uv_scale) \
  FIELD(vec3, canopy_center)             /* a tree's crown: its box's centre in model space */ \
  FIELD(int, is_crown)                   /* 0, or MEADOW_CROWN_*: a crown's leaves or a trunk in it (runtime/canopy.h) */ \
  FIELD(vec2, canopy_inv_extent)         /* one over its horizontal and vertical half extents */

#define MEADOW_GLSL_FIELD(type, name) type name;
#define MEADOW_GLSL_ARRAY(type, name, n) type name[n];

#define MEADOW_FRAME_UNIFORMS \
  struct PointLight { \
    MEADOW_POINT_LIGHT_FIELDS(MEADOW_GLSL_FIELD, MEADOW_GLSL_ARRAY) \
  }; \
  layout(std140, binding = MEADOW_UBO_FRAME) uniform Frame { \
    MEADOW_FRAME_FIELDS(MEADOW_GLSL_FIELD, MEADOW_GLSL_ARRAY) \
  };

// What changes between the views of one frame (the camera, each shadow cascade, the rain
// occluder): one slot of a buffer per view, bound before its passes. mesh.vert projects with it,
// so the depth passes of every view run the same vertex code (wind included).
#define MEADOW_PASS_UNIFORMS \
  layout(std140, binding = MEADOW_UBO_PASS) uniform Pass { \
    MEADOW_PASS_FIELDS(MEADOW_GLSL_FIELD, MEADOW_GLSL_ARRAY) \
  };

#define MEADOW_MATERIAL_UNIFORMS \
  layout(std140, binding = MEADOW_UBO_MATERIAL) uniform Material { \
    MEADOW_MATERIAL_FIELDS(MEADOW_GLSL_FIELD, MEADOW_GLSL_ARRAY) \
  } material; \
  layout(binding = MEADOW_TEX_BASE) uniform sampler2D u_base;

#define MEADOW_BATCH_TABLE \
  struct BatchData { \
    MEADOW_BATCH_FIELDS(MEADOW_GLSL_FIELD, MEADOW_GLSL_ARRAY) \
  }; \
  layout(std430, binding = MEADOW_SSBO_BATCHES) readonly buffer Batches { BatchData batches[]; };

// Counts a shaded fragment when the frame asks for it (counts.w). With early fragment tests
// a fragment that fails the depth test never runs the shader, so this counts shading work.
#define MEADOW_COUNT_SHADED \
  layout(binding = MEADOW_ATOMIC_SHADED, offset = 0) uniform atomic_uint shaded_fragments;

#endif
