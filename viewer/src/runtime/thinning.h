// Thinning a dense forest with distance: away from the eye, a tree in a crowd of trees that
// stand within a crown's radius of each other adds little to the picture but its cost. Each
// trees pack's instances are ranked once, when the pack arrives: a crowd keeps kThinKeep of its
// trees at rank 0 (kThinKeepDense in a dense stand, below), the largest crowns first (they
// make the crowd's outline), then in the order the pack lists them, so the choice is
// deterministic and no tree pops but where its LOD changes; the rest are rank 1. The camera
// draws every whole tree (LOD 0), and at half detail and as far forms only rank 0
// (drawn_rank); shadows take rank 0 only. So a crowd past whole-tree distance costs what the
// trees it keeps cost, however many stand in it.
//
// kThinKeep stands above the default scene's densest stands (up to about a dozen trees within
// a crown's reach of one, fewer within each other's): its pictures are the same with thinning as
// without (every golden, and the default view to the byte; docs/rendering.md, "Dense forests").
// Keeping 4 changed its far stands beyond the goldens' tolerance.
//
// A tree with kDenseStand or more others (of any rank) within its reach stands in a stand
// denser than any of the default scene's (whose most crowded tree has 11): it is rank 1 once
// kThinKeepDense rank 0 trees stand close to it. Such a stand reads as one canopy, which its
// largest crowns outline. At 10x and 50x the default scene's trees this made the frame 0.89x
// and 0.87x of keeping 8 (the sun's shadow pass 141 against 167 ms at 10x, 163 against 216
// at 50x; the two builds alternating in one run, docs/rendering.md "Dense forests"). Keeping 4
// outlined a 60-tree stand against the sky with 8 % fewer pixels than all of it; 5 keeps
// within the 5 % the view test allows. The default scene has no such tree: its ranks, and so
// its pictures, are as before.
#pragma once

#include <cstdint>
#include <meadow/pack/format.h>
#include <span>
#include <vector>

namespace meadow::view {

// Trunks nearer than this times their crowns' mean radius (half the wider side of each box)
// stand close; a crowd of close trees keeps kThinKeep of them at rank 0, or kThinKeepDense
// where a tree has kDenseStand others close to it.
inline constexpr float kThinReach = 1.0f;
inline constexpr uint32_t kThinKeep = 8;
inline constexpr uint32_t kDenseStand = 12, kThinKeepDense = 5;

// Each instance's rank: 0 kept at every distance, 1 drawn only whole (near).
std::vector<uint8_t> thinning_ranks(std::span<const pack::Instance> instances);

// The shadow views (the sun's cascades, the lamps' maps) thin whole trees too: a crowd's trees
// past the ones it keeps cast no shadow of their own, and stand in the shade of those that
// do. At 50x the default scene's trees, casting every whole tree made the frame 3.6x the 1x
// scene's against 2.3x (the sun's shadow pass 728 against 296 ms).
inline constexpr bool kThinShadowsWhole = true;

// The highest rank drawn at a LOD (0: whole tree; 1: half its triangles; 2 and on: far form);
// `whole_too`: in a view that thins whole trees as well.
inline uint8_t drawn_rank(uint32_t lod, bool whole_too = false) { return lod == 0 && !whole_too ? 1 : 0; }

}  // namespace meadow::view
