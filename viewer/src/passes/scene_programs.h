// The programs that draw the scene, shared by the passes that draw it (the shadow cascades, the
// sky occluder, the prepass and the shading passes). Each runs mesh.vert (the packs' vertices,
// instances and wind, the same in every pass) with a fragment stage of its own: lighting
// (mesh.frag), depth only (depth_opaque), the alpha test (depth_cutout), alpha to coverage
// (depth_coverage), and wireframe's and points' edges (mesh_edges.geom, mesh.frag's
// MEADOW_EDGES). And the sampler casters read their base colour through.
#pragma once

#include <string>

#include "gl.h"

namespace meadow::view {

struct ScenePrograms {
  gl::Program mesh, depth_opaque, depth_cutout, depth_coverage, edges;
  gl::Sampler caster;  // base textures as seen from the light: no anisotropy, one texel of one mip (bilinear when magnified)
  bool init(std::string& error);
};

}  // namespace meadow::view
