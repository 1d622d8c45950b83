#include "passes/scene_programs.h"

#include "shader_sources.h"

namespace meadow::view {

bool ScenePrograms::init(std::string& error) {
  const struct {
    gl::Program* program;
    const char *fragment, *name;
  } programs[] = {
      {&mesh, shaders::mesh_frag, "mesh"},
      {&depth_opaque, shaders::depth_opaque_frag, "depth_opaque"},
      {&depth_cutout, shaders::depth_cutout_frag, "depth_cutout"},
      {&depth_coverage, shaders::depth_coverage_frag, "depth_coverage"},
  };
  for (const auto& p : programs) {
    *p.program = gl::make_program(shaders::mesh_vert, p.fragment, p.name, error);
    if (!*p.program) return false;
  }
  // Casters seen from the light (shadow maps, the sky occluder) test their texture's alpha at
  // the map's resolution, where a texel of the mip it picks is about a texel of the map: one
  // mip, bilinear, is enough. Blending two mips (trilinear) or anisotropic filtering there
  // multiplies texel fetches (block decodes, on a software rasterizer) for an edge the shadow
  // filter blurs anyway; on llvmpipe the shadow pass of the default scene takes a third less
  // time with one mip.
  caster = gl::make_sampler(GL_LINEAR_MIPMAP_NEAREST, GL_LINEAR, GL_REPEAT);
  edges = gl::make_program({.vertex = shaders::mesh_vert,
                            .geometry = shaders::mesh_edges_geom,
                            .fragment = shaders::mesh_frag,
                            .defines = "#define MEADOW_EDGES 1\n"},
                           "mesh_edges", error);
  return bool(edges);
}

}  // namespace meadow::view
