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
  // Casters seen from the light (shadow maps, lamp maps, the sky occluder) test their
  // texture's alpha at the map's resolution, where a texel of the mip it picks is about a texel
  // of the map: one texel of one mip is enough. Blending two mips (trilinear), four texels
  // (bilinear) or anisotropic filtering there multiplies texel fetches (block decodes, on a
  // software rasterizer) for an edge the shadow filter blurs anyway. On llvmpipe the shadow
  // pass of the default scene took a third less time with one mip; one texel instead of four
  // takes another 11 % off it at 1024 texels a side and 36 % at 2048 (960x540, the default
  // camera, one quiet run of 3 rounds: 91 to 81 ms, 212 to 136 ms), with the same look (the
  // Look table's mean SSIM(1/4) 0.8594 against 0.8597). Where a texture is magnified instead
  // (a near cascade of 4096 texels, a lamp's map close to a tree) it stays bilinear, so leaf
  // shadows do not turn blocky and jump in the wind; that costs nothing where it is shrunk.
  caster = gl::make_sampler(GL_NEAREST_MIPMAP_NEAREST, GL_LINEAR, GL_REPEAT);
  edges = gl::make_program({.vertex = shaders::mesh_vert,
                            .geometry = shaders::mesh_edges_geom,
                            .fragment = shaders::mesh_frag,
                            .defines = "#define MEADOW_EDGES 1\n"},
                           "mesh_edges", error);
  return bool(edges);
}

}  // namespace meadow::view
