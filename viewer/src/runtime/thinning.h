// Thinning a dense forest with distance: away from the eye, a tree in a crowd of trees that
// stand within a crown's radius of each other adds little to the picture but its cost. Each
// trees pack's instances are ranked once, when the pack arrives: a crowd keeps kThinKeep of its
// trees (kThinKeepDense in a dense stand, below), the largest crowns first (they make the
// crowd's outline), then in the order the pack lists them, so the choice is deterministic and
// no tree pops but where its LOD changes; the rest are drawn only whole (kRankWhole). The
// camera draws every whole tree (LOD 0), and at half detail and as far forms only the kept ones
// (drawn_rank); shadows take the kept ones only, and the far cascades fewer of a dense stand's
// (kRankNotFar, below). So a crowd past whole-tree distance costs what the trees it keeps cost,
// however many stand in it.
//
// kThinKeep stands above the default scene's densest stands (up to about a dozen trees within
// a crown's reach of one, fewer within each other's): its pictures are the same with thinning as
// without (every golden, and the default view to the byte; docs/rendering.md, "Dense forests").
// Keeping 4 changed its far stands beyond the goldens' tolerance.
//
// A tree with kDenseStand or more others (of any rank) within its reach stands in a stand
// denser than any of the default scene's (whose most crowded tree has 11): it is drawn only whole once
// kThinKeepDense kept trees stand close to it. Such a stand reads as one canopy, which its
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
// stand close; a crowd of close trees keeps kThinKeep of them, or kThinKeepDense
// where a tree has kDenseStand others close to it.
inline constexpr float kThinReach = 1.0f;
inline constexpr uint32_t kThinKeep = 8;
inline constexpr uint32_t kDenseStand = 12, kThinKeepDense = 5;

// Each instance's rank: kRankKept, kRankNotFar or kRankWhole.
std::vector<uint8_t> thinning_ranks(std::span<const pack::Instance> instances);

// The shadow views (the sun's cascades, the lamps' maps) thin whole trees too: a crowd's trees
// past the ones it keeps cast no shadow of their own, and stand in the shade of those that
// do. At 50x the default scene's trees, casting every whole tree made the frame 3.6x the 1x
// scene's against 2.3x (the sun's shadow pass 728 against 296 ms).
inline constexpr bool kThinShadowsWhole = true;

// The far shadow cascades (kThinFarCascade and beyond: from about 25 m at the default shadow
// distance) draw fewer still of a dense stand: kThinKeepFar of each crowd of the trees it
// keeps. There a crown's shadow is a few texels of a coarse map and a dense stand's shade is
// one mass, which its largest crowns cast about as its five do; the first frame, which draws
// every cascade, paid most for them. The default scene has no dense stand, so its shadows are
// as before.
inline constexpr uint32_t kThinKeepFar = 2;
inline constexpr int kThinFarCascade = 2;

// The ranks: kept in every view; kept in every view but the far cascades (in a dense stand);
// drawn only whole (near the camera).
inline constexpr uint8_t kRankKept = 0, kRankNotFar = 1, kRankWhole = 2;

// The highest rank drawn at a LOD (0: whole tree; 1: half its triangles; 2 and on: far form);
// `whole_too`: in a view that thins whole trees as well; `far`: a far shadow cascade.
inline uint8_t drawn_rank(uint32_t lod, bool whole_too = false, bool far = false) {
  return far ? kRankKept : lod == 0 && !whole_too ? kRankWhole : kRankNotFar;
}

}  // namespace meadow::view
