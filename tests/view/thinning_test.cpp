// Dense forests thin out with distance (runtime/thinning.h): which instances keep which rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "runtime/thinning.h"

using namespace meadow;
using namespace meadow::view;

namespace {
// A tree standing at (x, z) whose crown is `radius` across its box's wider side, halved.
pack::Instance tree_at(float x, float z, float radius = 2.0f) {
  pack::Instance in{};
  in.transform[0] = in.transform[5] = in.transform[10] = 1.0f;
  in.transform[3] = x;
  in.transform[11] = z;
  in.bounds.min[0] = x - radius;
  in.bounds.max[0] = x + radius;
  in.bounds.min[1] = 0;
  in.bounds.max[1] = 8;
  in.bounds.min[2] = z - radius * 0.5f;
  in.bounds.max[2] = z + radius * 0.5f;
  return in;
}
size_t count_rank(const std::vector<uint8_t>& ranks, uint8_t r) { return size_t(std::count(ranks.begin(), ranks.end(), r)); }
}  // namespace

TEST(Thinning, TreesThatStandApartAreAllKept) {
  std::vector<pack::Instance> forest;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) forest.push_back(tree_at(float(i) * 2.5f, float(j) * 2.5f));  // 2.5 m apart, crowns 2 m
  const auto ranks = thinning_ranks(forest);
  ASSERT_EQ(ranks.size(), forest.size());
  // No two nearer than their crowns' radius: all rank 0.
  EXPECT_EQ(count_rank(ranks, 0), forest.size());
}

TEST(Thinning, ACrowdKeepsAFewTreesTheFirstListedFirst) {
  // kDenseStand trees within 0.5 m of one spot: every one is close to every other, and each
  // has one fewer than kDenseStand others near it (the default scene's most crowded tree has
  // 11): not a dense stand.
  std::vector<pack::Instance> crowd;
  for (uint32_t i = 0; i < kDenseStand; ++i) crowd.push_back(tree_at(0.05f * float(i % 4), 0.05f * float(i / 4)));
  const auto ranks = thinning_ranks(crowd);
  EXPECT_EQ(count_rank(ranks, 0), kThinKeep);
  EXPECT_EQ(count_rank(ranks, 1), crowd.size() - kThinKeep);
  // Among crowns of one size the order listed decides: the first are kept.
  for (size_t i = 0; i < kThinKeep; ++i) EXPECT_EQ(ranks[i], 0) << i;
  EXPECT_TRUE(std::is_sorted(ranks.begin(), ranks.end()));
}

TEST(Thinning, AStandDenserThanTheDefaultScenesKeepsFewerOfACrowd) {
  // One tree more: each has kDenseStand others near it, and the crowd keeps kThinKeepDense.
  std::vector<pack::Instance> crowd;
  for (uint32_t i = 0; i <= kDenseStand; ++i) crowd.push_back(tree_at(0.05f * float(i % 4), 0.05f * float(i / 4)));
  auto ranks = thinning_ranks(crowd);
  EXPECT_EQ(count_rank(ranks, 0), kThinKeepDense);
  for (size_t i = 0; i < kThinKeepDense; ++i) EXPECT_EQ(ranks[i], 0) << i;
  EXPECT_TRUE(std::is_sorted(ranks.begin(), ranks.end()));
  // 100 at one spot: the same few.
  crowd.clear();
  for (int i = 0; i < 100; ++i) crowd.push_back(tree_at(0.05f * float(i % 10), 0.05f * float(i / 10)));
  ranks = thinning_ranks(crowd);
  EXPECT_EQ(count_rank(ranks, 0), kThinKeepDense);
  // Two dense stands 3 m apart, beyond the 2 m reach of their crowns: each its own crowd.
  crowd.clear();
  for (int i = 0; i < 20; ++i) crowd.push_back(tree_at(0.01f * float(i), 0, 2.0f));  // dense: 19 others each
  for (int i = 0; i < 20; ++i) crowd.push_back(tree_at(3.0f + 0.01f * float(i), 0, 2.0f));
  ranks = thinning_ranks(crowd);
  EXPECT_EQ(count_rank(ranks, 0), 2 * kThinKeepDense);
}

TEST(Thinning, TheTreeThatMakesAStandDenseMayStandInTheNextCellAtTheEdgeOfItsReach) {
  // kDenseStand trees at one spot (crowns 2 m: a reach of 2 m, the grid's cell), and one more,
  // listed last, 1.9 m off across a cell's edge: each tree at the spot has kDenseStand others
  // within its reach, the far one among them, so the spot keeps kThinKeepDense, and the far
  // one, close to those, is thinned too. 2.1 m off, beyond the reach, each at the spot has one
  // fewer: the spot keeps kThinKeep and the far tree stands apart.
  for (const float off : {1.9f, 2.1f}) {
    std::vector<pack::Instance> stand;
    for (uint32_t i = 0; i < kDenseStand; ++i) stand.push_back(tree_at(0.05f + 0.001f * float(i), 0.05f, 2.0f));
    stand.push_back(tree_at(0.05f - off, 0.05f, 2.0f));
    const auto ranks = thinning_ranks(stand);
    if (off < 2.0f) {
      EXPECT_EQ(count_rank(ranks, 0), kThinKeepDense) << off;
      EXPECT_EQ(ranks.back(), 1) << off;
    } else {
      EXPECT_EQ(count_rank(ranks, 0), kThinKeep + 1) << off;
      EXPECT_EQ(ranks.back(), 0) << off;
    }
  }
}

TEST(Thinning, ACrowdKeepsItsLargestCrowns) {
  // Trees at one spot (a dense stand), as many with a crown twice the others' as a crowd keeps,
  // among them.
  const size_t every = 5, count = every * kThinKeepDense;
  std::vector<pack::Instance> crowd;
  for (size_t i = 0; i < count; ++i) crowd.push_back(tree_at(0.01f * float(i), 0, i % every == every - 1 ? 4.0f : 2.0f));
  const auto ranks = thinning_ranks(crowd);
  for (size_t i = every - 1; i < count; i += every) EXPECT_EQ(ranks[i], 0) << "the large crown " << i;
  EXPECT_EQ(count_rank(ranks, 0), kThinKeepDense);
}

TEST(Thinning, ClosenessIsMeasuredInTheCrownsOwnSize) {
  // Twelve trees 1 m apart in a row: small crowns (0.5 m) stand apart, big ones (20 m) crowd
  // (each with 11 others near it: not a dense stand).
  std::vector<pack::Instance> small, big;
  for (int i = 0; i < 12; ++i) {
    small.push_back(tree_at(float(i), 0, 0.5f));
    big.push_back(tree_at(float(i), 0, 20.0f));
  }
  EXPECT_EQ(count_rank(thinning_ranks(small), 0), small.size());
  EXPECT_EQ(count_rank(thinning_ranks(big), 0), kThinKeep);
}

TEST(Thinning, RanksAreThoseOfTheRuleTreeByTreeInAScatteredForest) {
  // A seeded scatter over 80 m with crowns of 0.5 to 6 m, denser in one corner, its neighbours
  // in many grid cells, against the rule applied to every pair: largest crowns first (then in
  // order), a tree is rank 1 once kThinKeep rank 0 trees stand within the reach of it, or
  // kThinKeepDense where kDenseStand trees of any rank do.
  uint32_t seed = 7;
  auto rand = [&] {
    seed = seed * 1664525u + 1013904223u;
    return float(seed >> 8) / float(1u << 24);
  };
  std::vector<pack::Instance> forest;
  for (int i = 0; i < 1500; ++i) {
    const float spread = i % 3 == 0 ? 10.0f : 80.0f;
    forest.push_back(tree_at(spread * rand() - 40.0f, spread * rand() - 40.0f, 0.5f + 5.5f * rand() * rand()));
  }
  const auto ranks = thinning_ranks(forest);
  std::vector<size_t> order(forest.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto radius = [&](size_t i) { return 0.5f * std::max(forest[i].bounds.max[0] - forest[i].bounds.min[0], forest[i].bounds.max[2] - forest[i].bounds.min[2]); };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return radius(a) > radius(b); });
  auto near = [&](size_t i, size_t j) {
    const float dx = forest[i].transform[3] - forest[j].transform[3], dz = forest[i].transform[11] - forest[j].transform[11];
    const float reach = kThinReach * 0.5f * (radius(i) + radius(j));
    return dx * dx + dz * dz < reach * reach;
  };
  std::vector<size_t> kept;
  std::vector<uint8_t> want(forest.size(), 1);
  size_t dense = 0;
  for (size_t i : order) {
    uint32_t around = 0, close = 0;
    for (size_t j = 0; j < forest.size(); ++j) around += j != i && near(i, j);
    for (size_t j : kept) close += near(i, j);
    dense += around >= kDenseStand;
    if (close < (around >= kDenseStand ? kThinKeepDense : kThinKeep)) {
      want[i] = 0;
      kept.push_back(i);
    }
  }
  EXPECT_EQ(ranks, want);
  EXPECT_GT(dense, 100u) << "the corner is a dense stand";
  EXPECT_LT(dense, 1000u) << "the rest is not";
  EXPECT_GT(count_rank(want, 1), 50u) << "the dense corner thins";
  EXPECT_GT(count_rank(want, 0), 500u);
}

TEST(Thinning, WholeTreesAreAllDrawnAndFartherOnlyTheKeptOnes) {
  EXPECT_EQ(drawn_rank(0), 1);  // whole trees: every rank
  EXPECT_EQ(drawn_rank(1), 0);  // half detail
  EXPECT_EQ(drawn_rank(2), 0);  // far forms
  EXPECT_EQ(drawn_rank(3), 0);
  EXPECT_EQ(drawn_rank(0, true), 0);  // a view that thins whole trees too
}

TEST(Thinning, NoTreesAndSizelessTreesAreHandled) {
  EXPECT_TRUE(thinning_ranks({}).empty());
  std::vector<pack::Instance> points(5, tree_at(0, 0, 0.0f));
  const auto ranks = thinning_ranks(points);
  EXPECT_EQ(count_rank(ranks, 0), points.size());
}
