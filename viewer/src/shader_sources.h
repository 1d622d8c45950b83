// The GLSL of shaders/, as the build embedded it (interface header prepended, includes inserted:
// cmake/shader_text.cmake).
#pragma once

namespace meadow::view::shaders {
extern const char* const mesh_vert;
extern const char* const mesh_frag;
extern const char* const mesh_edges_geom;
extern const char* const depth_opaque_frag;
extern const char* const depth_cutout_frag;
extern const char* const depth_coverage_frag;
extern const char* const sky_vert;
extern const char* const sky_frag;
extern const char* const overlay_vert;
extern const char* const overlay_frag;
extern const char* const shadow_view_vert;
extern const char* const shadow_view_frag;
extern const char* const rain_vert;
extern const char* const rain_frag;
extern const char* const snow_vert;
extern const char* const snow_frag;
extern const char* const lightning_vert;
extern const char* const lightning_frag;
extern const char* const lamp_depth_frag;
extern const char* const smoke_vert;
extern const char* const smoke_frag;
}  // namespace meadow::view::shaders
