// The order process_mesh() puts a mesh's triangles in before anything that follows an order.
#pragma once

#include "meadow/cook/geometry.h"

namespace meadow::cook {

// Orders a mesh's triangles by what they are, not by where a source lists them: Blender's OBJ
// writer lists the same faces (and their normals) in another order from one export of a scene
// to the next, and every step after this one (welding, computed normals, the cache, overdraw and
// fetch optimizers) follows the order it is given, so the pack would differ. Each triangle
// starts where its corners, compared in turn, are least (the winding kept); triangles go in the Morton order of their
// centres over the mesh's box (the optimizers then start from neighbours, not from a scatter),
// ties broken by their corners' bytes. Triangles identical in every corner are interchangeable.
// Needs finite positions.
void canonical_order(Triangles& in);

}  // namespace meadow::cook
