#include "runtime/thinning.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <unordered_map>

namespace meadow::view {

namespace {

struct Tree {
  glm::vec2 ground;  // the trunk's place (x, z)
  float radius;      // the crown's
};

// The instances' places and crowns.
std::vector<Tree> trees_of(std::span<const pack::Instance> instances) {
  std::vector<Tree> trees;
  trees.reserve(instances.size());
  for (const pack::Instance& in : instances) {
    const float w = std::max(in.bounds.max[0] - in.bounds.min[0], in.bounds.max[2] - in.bounds.min[2]);
    trees.push_back({{in.transform[3], in.transform[11]}, 0.5f * w});
  }
  return trees;
}

// A uniform grid over the ground of some of the trees (every tree, or the trees kept so far),
// `cell` metres a side: a tree's close neighbours are in the 3 x 3 cells about it when `cell`
// is the widest reach.
class Grid {
 public:
  explicit Grid(float cell) : cell_(cell) {}
  void add(uint32_t i, glm::vec2 p) { cells_[key(cell_of(p))].push_back(i); }
  // How many of the trees in the grid, tree `self` aside, stand nearer to tree `self` than
  // kThinReach times their mean crown radius; counting stops at `enough`. Its own cell first,
  // where a dense stand reaches `enough` soonest.
  uint32_t close_to(uint32_t self, const std::vector<Tree>& trees, uint32_t enough) const {
    static constexpr glm::ivec2 kCells[9] = {{0, 0}, {-1, -1}, {0, -1}, {1, -1}, {-1, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    const Tree& t = trees[self];
    uint32_t close = 0;
    const glm::ivec2 c = cell_of(t.ground);
    for (const glm::ivec2& offset : kCells) {
      const auto it = cells_.find(key(c + offset));
      if (it == cells_.end()) continue;
      for (uint32_t j : it->second) {
        const float near = kThinReach * 0.5f * (t.radius + trees[j].radius);
        const glm::vec2 d = trees[j].ground - t.ground;
        if (j != self && glm::dot(d, d) < near * near && ++close >= enough) return close;
      }
    }
    return close;
  }

 private:
  float cell_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
  glm::ivec2 cell_of(glm::vec2 p) const { return glm::ivec2(glm::floor(p / cell_)); }
  static uint64_t key(glm::ivec2 c) { return (uint64_t(uint32_t(c.x)) << 32) | uint32_t(c.y); }
};

}  // namespace

std::vector<uint8_t> thinning_ranks(std::span<const pack::Instance> instances) {
  const std::vector<Tree> trees = trees_of(instances);
  std::vector<uint8_t> rank(trees.size(), kRankWhole);
  float widest = 0;
  for (const Tree& t : trees) widest = std::max(widest, t.radius);
  if (trees.empty() || widest <= 0) {
    std::fill(rank.begin(), rank.end(), kRankKept);
    return rank;
  }
  // The grid's cell is the widest reach, so that a tree's close neighbours are always in the
  // cells about it. One grid holds every tree (how dense a tree's stand is), the other the trees
  // kept so far (and a third, below, those the far cascades keep).
  const float cell = std::max(kThinReach * widest, 1e-3f);
  Grid all(cell), grid(cell);
  for (uint32_t i = 0; i < trees.size(); ++i) all.add(i, trees[i].ground);
  // The largest crowns first (they make a crowd's outline), then in the pack's order.
  std::vector<uint32_t> order(trees.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return trees[a].radius > trees[b].radius; });
  // A tree is kept while fewer kept trees stand close to it than its crowd keeps: kThinKeep,
  // or kThinKeepDense in a dense stand (counted only where it decides the rank).
  static_assert(kThinKeepDense <= kThinKeep);
  std::vector<uint32_t> kept_in_order;
  for (uint32_t i : order) {
    const uint32_t kept = grid.close_to(i, trees, kThinKeep);
    const bool dense = kept >= kThinKeepDense && kept < kThinKeep && all.close_to(i, trees, kDenseStand) >= kDenseStand;
    rank[i] = kept >= kThinKeep || dense ? kRankWhole : kRankKept;
    if (rank[i] == kRankKept) {
      grid.add(i, trees[i].ground);
      kept_in_order.push_back(i);
    }
  }
  // The far cascades: of the kept trees in a dense stand, in the same order, a tree is left out
  // once kThinKeepFar of those the far cascades keep stand close to it.
  static_assert(kThinKeepFar <= kThinKeepDense);
  Grid far(cell);
  for (uint32_t i : kept_in_order) {
    if (far.close_to(i, trees, kThinKeepFar) >= kThinKeepFar && all.close_to(i, trees, kDenseStand) >= kDenseStand) {
      rank[i] = kRankNotFar;
      continue;
    }
    far.add(i, trees[i].ground);
  }
  return rank;
}

}  // namespace meadow::view
