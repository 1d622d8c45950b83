// The ground the viewer keeps its camera above: static.mpk's heightfield (GroundGrid and
// GroundHeights in format.h), baked from the triangles of the scene's ground objects.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <span>
#include <string>
#include <vector>

#include "meadow/pack/format.h"

namespace meadow::cook {

// The finest spacing of the heightfield. With at most pack::kMaxGroundSamples (512) samples a
// side, a ground up to 127.75 m across is sampled every 0.25 m and a larger one more coarsely
// (a 2 km terrain every 3.9 m). A quarter of the default valley's 1 m vertex spacing keeps the
// bilinear height between samples within centimetres of the triangles, far under the camera's
// 1 m clearance, and no finer is of use to an eye a metre up; the cap keeps the samples of any
// scene within 1 MiB of the pack and the bake within a few milliseconds.
inline constexpr float kMinGroundCell = 0.25f;

struct GroundField {
  pack::GroundGrid grid{};     // grid.columns == 0: no ground (no triangle is seen from above)
  std::vector<float> heights;  // grid.columns * grid.rows, row by row
};

// A regular grid over the x/z extent of the triangles (world space, Y up) that are seen from
// above or below; each sample is the height of the highest triangle over it (rasterized: the
// sample lies inside the triangle's x/z projection, edges included), or pack::kNoGround.
// Triangles seen edge-on (walls) and triangles with a non-finite corner are no ground.
GroundField bake_ground(std::span<const glm::vec3> positions, std::span<const uint32_t> indices);

}  // namespace meadow::cook
