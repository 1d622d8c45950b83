// Which batches are a tree's crown, and the box that stands for its shape. Leaves deep in a crown
// see less of the sky through the leaves around them (mesh.vert's canopy_openness); the sun's
// light the shadow maps shade leaf by leaf, and the same term stands in for them only where they
// do not reach (mesh.frag). Without GL, so the rule is unit-tested.
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <vector>

#include "meadow/pack/format.h"

namespace meadow::view {

struct Canopy {
  glm::vec3 center{0.0f};        // the crown's box, in the batch's model space
  float inv_radius = 0.0f;       // one over its larger horizontal half extent
  float inv_half_height = 0.0f;  // one over its vertical half extent
};

// A cutout batch (leaves, needles, a far form's card) of an instanced pack (trees) is a crown;
// trunks, the static scenery's cutouts (grass blades) and flat or empty boxes are not.
std::optional<Canopy> canopy_of(pack::PackKind kind, const pack::Batch& batch, pack::AlphaMode material_alpha);

// What a batch of a pack is to a tree's crown.
enum class CrownPart : int { None = 0, Leaves = 1, Trunk = 2 };  // the batch table's is_crown
struct BatchCrown {
  CrownPart part = CrownPart::None;
  Canopy box;  // Leaves: its own box (canopy_of); Trunk: the mesh's finest crown batches' box
};

// Every batch's part in a crown: a crown batch (canopy_of) is Leaves; an opaque batch of a tree
// mesh with crown batches is a Trunk standing in the box of the finest level's (as crowns_of
// takes them: a coarser level's far card spans the whole tree, trunk and all), which shades it
// where it stands inside (mesh.vert): a pine's trunk deep in its needles sees as little of the
// sky as they do, as in Cycles (forest_edge: 24/255 of red against Cycles's 7). A mesh without
// crown batches has no trunk.
std::vector<BatchCrown> batch_crowns(pack::PackKind kind, std::span<const pack::Mesh> meshes,
                                     std::span<const pack::Batch> batches, std::span<const pack::Material> materials);

}  // namespace meadow::view

namespace meadow::view {

// A tree's crown in the world, as the forest's shade reckons it: a ball standing for the crown's
// leaves over the tree's foot.
struct Crown {
  glm::vec2 xz{0.0f};     // the crown's centre over the ground
  float radius = 0.0f;    // its larger horizontal half extent (m)
  float center_y = 0.0f;  // height of its centre
  float top_y = 0.0f;     // height of its top
  float foot_y = 0.0f;    // height of the tree's foot (the ground it stands on)
};

// The crown of each instance of an instanced pack: the box of its mesh's finest crown batches
// (canopy_of) placed by the instance. Instances whose mesh has no crown are skipped.
std::vector<Crown> crowns_of(pack::PackKind kind, std::span<const pack::Instance> instances,
                             std::span<const pack::Mesh> meshes, std::span<const pack::Batch> batches,
                             std::span<const pack::Material> materials);

// How much of the sky the forest leaves open over the ground, on a grid over the crowns: a
// forest's floor (and the trunks and bushes on it) sees the sky only between the crowns
// overhead, which Cycles traces and the viewer's sky light, coming from an open sky, cannot.
// Each texel holds
//   x  the sky's light reaching the ground there, 0..1 (cosine-weighted, through the crowns'
//      leaves: a crown of radius r whose centre lies at distance D and elevation e blocks about
//      density * r^2 / D^2 * sin(e) of it, exact straight under a ball; the crowns' blocking
//      adds up as optical depth),
//   y  the height of the ground under the crowns (the feet of the crowns around, weighted by
//      how much each blocks),
//   z  the height of the canopy's top (the highest crown around).
// A surface between y and z takes x, fading to fully open at the canopy's top (mesh.frag).
struct ForestShade {
  glm::vec2 origin{0.0f};  // world x, z of texel (0, 0)'s corner
  float cell = 1.0f;       // metres per texel
  int width = 0, height = 0;
  std::vector<glm::vec3> texels;  // row-major, z rows
  bool empty() const { return texels.empty(); }
};

// Leaves stop this much of the light that meets a crown.
inline constexpr float kCrownDensity = 0.75f;

// The shade of `crowns` on a grid of `cell` metres (at most max_side texels a side: the cell
// grows for a wide forest). Empty for no crowns.
ForestShade forest_shade(std::span<const Crown> crowns, float cell = 2.0f, int max_side = 256);

}  // namespace meadow::view
