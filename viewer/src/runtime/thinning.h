// Thinning a dense forest with distance: far away, a tree in a crowd of trees that stand
// within a crown's radius of each other adds little to the picture but its cost. Each trees
// pack's instances get a rank once, when the pack arrives (the largest crowns first, which
// make a crowd's outline, then in the order the pack lists them: the choice is deterministic
// and a tree pops only where its LOD changes): a crowd keeps kThinKeep[0] of its trees at
// rank 0, kThinKeep[1] at rank 1 or lower, and so on; the last rank takes the rest. The camera
// draws every rank of whole trees, ranks 0 and 1 at half detail and rank 0 as far forms
// (ranks_drawn); shadow views draw rank 0 only, whose shadows merge with the crowd's anyway.
// So a far crowd costs what kThinKeep[0] of its trees cost, however many stand in it.
//
// The counts are set above the default scene's densest stands (up to a dozen trees within a
// crown's radius): its pictures are the same with thinning as without (the goldens, and the
// default view to the byte; docs/rendering.md, "Dense forests"). Fewer (4 for far forms or
// shadows) change its far stands beyond the goldens' tolerance.
#pragma once

#include <array>
#include <cstdint>
#include <meadow/pack/format.h>
#include <span>
#include <vector>

namespace meadow::view {

// Trunks nearer than this times their crowns' mean radius (half the wider side of each box)
// stand close; a crowd of close trees keeps kThinKeep[r] of them at rank r or lower (the first
// listed), the last rank the rest.
inline constexpr float kThinReach = 1.0f;
inline constexpr std::array<uint32_t, 3> kThinKeep{8, 12, 24};
inline constexpr uint8_t kThinRanks = uint8_t(kThinKeep.size() + 1);

std::vector<uint8_t> thinning_ranks(std::span<const pack::Instance> instances);

// The highest rank the shadow views (the sun's cascades, the lamps' maps) draw, at any LOD.
inline constexpr uint8_t kThinShadowRank = 0;

// The highest rank the camera draws at a LOD (0: whole tree; 1: half its triangles; 2 and on:
// far form).
inline uint8_t ranks_drawn(uint32_t lod) { return lod == 0 ? 3 : lod == 1 ? 1 : 0; }

}  // namespace meadow::view
