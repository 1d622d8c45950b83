#include "passes/opaque.h"

#include "interface.h"

namespace meadow::view {

// Wireframe and points shade the edges or corners (mesh_edges.geom, mesh.frag's MEADOW_EDGES)
// of the opaque and cutout triangles the prepass found visible, and those of blended geometry
// (which writes no depth, blended as in solid) tested against them.
void OpaquePass::run(PassContext& c, const ScenePrograms& programs, const DrawList& list, RenderMode mode) {
  c.begin(c.lit({}, {{MEADOW_TEX_BASE, 0}}));  // base colour through each texture's own filtering
  const PipelineDesc equal{.depth_compare = DepthCompare::Equal, .depth_write = Switch::Off};
  if (mode == RenderMode::Solid) {
    c.draw(list, pack::AlphaMode::Opaque, programs.mesh.id(), equal);
    return;
  }
  glProgramUniform1i(programs.edges.id(), 0, mode == RenderMode::Wireframe ? 1 : 2);  // u_edge_mode
  // Not EQUAL: llvmpipe rasterizes a triangle that went through a geometry stage to depths a
  // little off those of the same triangle in the prepass, which had none (running the stage
  // there too would double its cost, most of these modes' own). Drawn a hair nearer instead.
  const PipelineDesc visible{.depth_compare = DepthCompare::NearerOrEqual, .depth_write = Switch::Off,
                             .slope_bias = 1.0f, .constant_bias = 1.0f};
  c.draw(list, pack::AlphaMode::Opaque, programs.edges.id(), visible);
  c.draw(list, pack::AlphaMode::Cutout, programs.edges.id(), visible);
  c.draw(list, pack::AlphaMode::Blend, programs.edges.id(),
         {.depth_compare = DepthCompare::NearerOrEqual, .depth_write = Switch::Off, .blend = BlendMode::Alpha});
}

}  // namespace meadow::view
