// The blocks shaders/interface.h declares for C++ and GLSL alike, as C++ structs: each member a
// glm type aligned as std140 (std430 for the batch table) aligns it in GLSL, so that both sides
// lay the list of members out the same. A vec3 is 12 bytes aligned to 16, and a scalar after it
// takes its fourth slot, as in GLSL; an array's elements must be 16 bytes apart (std140 rounds
// every array's stride up to 16), which the array macro checks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <string>

#include "gl.h"
#include "interface.h"

namespace meadow::view {

namespace glsl {
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using mat4 = glm::mat4;

// A member's base alignment in std140 and std430: a scalar's own size, a vec2 twice that, a
// vec3, a vec4, a matrix and a struct of them 16.
template <class T>
inline constexpr size_t kAlign = 16;
template <>
inline constexpr size_t kAlign<float> = 4;
template <>
inline constexpr size_t kAlign<int> = 4;
template <>
inline constexpr size_t kAlign<vec2> = 8;

#define MEADOW_CXX_FIELD(type, name) alignas(kAlign<type>) type name;
#define MEADOW_CXX_ARRAY(type, name, n)                                         \
  static_assert(sizeof(type) % 16 == 0, "std140 puts array elements 16 bytes apart"); \
  alignas(16) type name[n];

struct PointLight {
  MEADOW_POINT_LIGHT_FIELDS(MEADOW_CXX_FIELD, MEADOW_CXX_ARRAY)
};
struct FrameUniforms {
  MEADOW_FRAME_FIELDS(MEADOW_CXX_FIELD, MEADOW_CXX_ARRAY)
};
struct PassUniforms {
  MEADOW_PASS_FIELDS(MEADOW_CXX_FIELD, MEADOW_CXX_ARRAY)
};
struct MaterialUniforms {
  MEADOW_MATERIAL_FIELDS(MEADOW_CXX_FIELD, MEADOW_CXX_ARRAY)
};
struct BatchData {
  MEADOW_BATCH_FIELDS(MEADOW_CXX_FIELD, MEADOW_CXX_ARRAY)
};

#undef MEADOW_CXX_FIELD
#undef MEADOW_CXX_ARRAY

// The layouts GLSL gives the blocks (std140 rules worked by hand), so a change to a list that
// the two sides would lay out differently fails here.
static_assert(sizeof(PointLight) == 32);
static_assert(offsetof(PointLight, range) == 12);
static_assert(offsetof(PointLight, color) == 16 && offsetof(PointLight, shadow_map) == 28);
static_assert(offsetof(FrameUniforms, time) == 140 && offsetof(FrameUniforms, point_lights) == 208);
static_assert(offsetof(FrameUniforms, point_light_count) == 464);
static_assert(offsetof(FrameUniforms, wind_strength) == 488);
static_assert(offsetof(FrameUniforms, camera_forward) == 496);
static_assert(offsetof(FrameUniforms, shadow_matrix) == 512);
static_assert(offsetof(FrameUniforms, shadow_map_texel) == 804);
static_assert(offsetof(FrameUniforms, sky_matrix) == 848);
static_assert(offsetof(FrameUniforms, haze_inv_distance) == 952);
static_assert(offsetof(FrameUniforms, sky_sh) == 960);
static_assert(offsetof(FrameUniforms, sky_light_valid) == 1116);
static_assert(offsetof(FrameUniforms, forest_inv_extent) == 1128);
static_assert(offsetof(FrameUniforms, reflection_lods) == 1144);
static_assert(offsetof(FrameUniforms, reflection_uv) == 1152 && offsetof(FrameUniforms, reflection_uv_max) == 1168);
static_assert(offsetof(FrameUniforms, snow_cover) == 1184);
static_assert(offsetof(FrameUniforms, flash_direction) == 1200 && offsetof(FrameUniforms, flash) == 1212);
static_assert(offsetof(FrameUniforms, flash_color) == 1216 && offsetof(FrameUniforms, lamp_shadow_texel) == 1228);
static_assert(sizeof(FrameUniforms) == 1232);
static_assert(offsetof(MaterialUniforms, specular_strength) == 28);
static_assert(offsetof(MaterialUniforms, textured) == 44);
static_assert(offsetof(PassUniforms, pass_mirror) == 140 && offsetof(PassUniforms, pass_clip_plane) == 144);
static_assert(offsetof(PassUniforms, pass_lamp_range) == 160 && sizeof(PassUniforms) == 176);
static_assert(sizeof(MaterialUniforms) == 48);
// std430: the table's stride is the struct's size rounded up to its alignment (16).
static_assert(offsetof(BatchData, uv_offset) == 32 && offsetof(BatchData, is_crown) == 60);
static_assert(offsetof(BatchData, canopy_inv_extent) == 64 && sizeof(BatchData) == 80);
}  // namespace glsl

using glsl::BatchData;
using glsl::FrameUniforms;
using glsl::MaterialUniforms;
using glsl::PassUniforms;

// Whether the driver lays out the blocks of `program` (one that runs mesh.vert and mesh.frag)
// as C++ does, member by member; false with the first difference in `error`.
bool check_block_layouts(GLuint program, std::string& error);

}  // namespace meadow::view
