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
  EXPECT_EQ(count_rank(ranks, kRankKept), forest.size());
}

TEST(Thinning, ACrowdKeepsAFewTreesTheFirstListedFirst) {
  // kDenseStand trees within 0.5 m of one spot: every one is close to every other, and each
  // has one fewer than kDenseStand others near it (the default scene's most crowded tree has
  // 11): not a dense stand.
  std::vector<pack::Instance> crowd;
  for (uint32_t i = 0; i < kDenseStand; ++i) crowd.push_back(tree_at(0.05f * float(i % 4), 0.05f * float(i / 4)));
  const auto ranks = thinning_ranks(crowd);
  EXPECT_EQ(count_rank(ranks, kRankKept), kThinKeep);
  EXPECT_EQ(count_rank(ranks, kRankWhole), crowd.size() - kThinKeep);
  EXPECT_EQ(count_rank(ranks, kRankNotFar), 0u) << "not a dense stand: the far cascades take every kept tree";
  // Among crowns of one size the order listed decides: the first are kept.
  for (size_t i = 0; i < kThinKeep; ++i) EXPECT_EQ(ranks[i], kRankKept) << i;
  EXPECT_TRUE(std::is_sorted(ranks.begin(), ranks.end()));
}

TEST(Thinning, AStandDenserThanTheDefaultScenesKeepsFewerOfACrowd) {
  // One tree more: each has kDenseStand others near it, and the crowd keeps kThinKeepDense.
  std::vector<pack::Instance> crowd;
  for (uint32_t i = 0; i <= kDenseStand; ++i) crowd.push_back(tree_at(0.05f * float(i % 4), 0.05f * float(i / 4)));
  auto ranks = thinning_ranks(crowd);
  // Of the kThinKeepDense it keeps, the far cascades take the first kThinKeepFar.
  EXPECT_EQ(count_rank(ranks, kRankKept), kThinKeepFar);
  EXPECT_EQ(count_rank(ranks, kRankNotFar), kThinKeepDense - kThinKeepFar);
  for (size_t i = 0; i < kThinKeepFar; ++i) EXPECT_EQ(ranks[i], kRankKept) << i;
  for (size_t i = kThinKeepFar; i < kThinKeepDense; ++i) EXPECT_EQ(ranks[i], kRankNotFar) << i;
  EXPECT_TRUE(std::is_sorted(ranks.begin(), ranks.end()));
  // 100 at one spot: the same few.
  crowd.clear();
  for (int i = 0; i < 100; ++i) crowd.push_back(tree_at(0.05f * float(i % 10), 0.05f * float(i / 10)));
  ranks = thinning_ranks(crowd);
  EXPECT_EQ(count_rank(ranks, kRankKept) + count_rank(ranks, kRankNotFar), kThinKeepDense);
  EXPECT_EQ(count_rank(ranks, kRankKept), kThinKeepFar);
  // Two dense stands 3 m apart, beyond the 2 m reach of their crowns: each its own crowd.
  crowd.clear();
  for (int i = 0; i < 20; ++i) crowd.push_back(tree_at(0.01f * float(i), 0, 2.0f));  // dense: 19 others each
  for (int i = 0; i < 20; ++i) crowd.push_back(tree_at(3.0f + 0.01f * float(i), 0, 2.0f));
  ranks = thinning_ranks(crowd);
  EXPECT_EQ(count_rank(ranks, kRankKept) + count_rank(ranks, kRankNotFar), 2 * kThinKeepDense);
  EXPECT_EQ(count_rank(ranks, kRankKept), 2 * kThinKeepFar);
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
      EXPECT_EQ(count_rank(ranks, kRankKept) + count_rank(ranks, kRankNotFar), kThinKeepDense) << off;
      EXPECT_EQ(ranks.back(), kRankWhole) << off;
    } else {
      EXPECT_EQ(count_rank(ranks, kRankKept), kThinKeep + 1) << off;
      EXPECT_EQ(ranks.back(), kRankKept) << off;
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
  for (size_t i = every - 1; i < count; i += every) EXPECT_NE(ranks[i], kRankWhole) << "the large crown " << i;
  EXPECT_EQ(count_rank(ranks, kRankKept) + count_rank(ranks, kRankNotFar), kThinKeepDense);
  // The far cascades keep the largest of those.
  for (size_t i = 0; i < count; ++i) {
    if (ranks[i] == kRankKept) {
      EXPECT_EQ(i % every, every - 1) << "a far cascade's tree " << i;
    }
  }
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
  EXPECT_EQ(count_rank(thinning_ranks(big), kRankKept), kThinKeep);
}

TEST(Thinning, RanksAreThoseOfTheRuleTreeByTreeInAScatteredForest) {
  // A seeded scatter over 80 m with crowns of 0.5 to 6 m, denser in one corner, its neighbours
  // in many grid cells, against the rule applied to every pair: largest crowns first (then in
  // order), a tree is drawn only whole once kThinKeep kept trees stand within the reach of it,
  // or kThinKeepDense where kDenseStand trees of any rank do; then, in the same order, a kept
  // tree with kDenseStand trees about it is left out of the far cascades once kThinKeepFar of
  // the trees they keep stand within its reach.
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
  std::vector<size_t> kept, far;
  std::vector<uint8_t> want(forest.size(), kRankWhole);
  std::vector<bool> is_dense(forest.size(), false);
  size_t dense = 0;
  for (size_t i : order) {
    uint32_t around = 0, close = 0;
    for (size_t j = 0; j < forest.size(); ++j) around += j != i && near(i, j);
    for (size_t j : kept) close += near(i, j);
    is_dense[i] = around >= kDenseStand;
    dense += is_dense[i];
    if (close < (is_dense[i] ? kThinKeepDense : kThinKeep)) {
      want[i] = kRankKept;
      kept.push_back(i);
    }
  }
  for (size_t i : kept) {
    uint32_t close = 0;
    for (size_t j : far) close += near(i, j);
    if (is_dense[i] && close >= kThinKeepFar) {
      want[i] = kRankNotFar;
    } else {
      far.push_back(i);
    }
  }
  EXPECT_EQ(ranks, want);
  EXPECT_GT(count_rank(want, kRankNotFar), 20u) << "the far cascades thin the dense corner";
  EXPECT_GT(dense, 100u) << "the corner is a dense stand";
  EXPECT_LT(dense, 1000u) << "the rest is not";
  EXPECT_GT(count_rank(want, kRankWhole), 50u) << "the dense corner thins";
  EXPECT_GT(count_rank(want, kRankKept), 500u);
}

TEST(Thinning, WholeTreesAreAllDrawnAndFartherOnlyTheKeptOnes) {
  EXPECT_EQ(drawn_rank(0), kRankWhole);  // whole trees: every rank
  EXPECT_EQ(drawn_rank(1), kRankNotFar);  // half detail: the kept ones
  EXPECT_EQ(drawn_rank(2), kRankNotFar);  // far forms
  EXPECT_EQ(drawn_rank(3), kRankNotFar);
  EXPECT_EQ(drawn_rank(0, true), kRankNotFar);  // a view that thins whole trees too
  for (uint32_t lod = 0; lod < 4; ++lod) EXPECT_EQ(drawn_rank(lod, true, true), kRankKept);  // a far cascade
}

TEST(Thinning, NoTreesAndSizelessTreesAreHandled) {
  EXPECT_TRUE(thinning_ranks({}).empty());
  std::vector<pack::Instance> points(5, tree_at(0, 0, 0.0f));
  const auto ranks = thinning_ranks(points);
  EXPECT_EQ(count_rank(ranks, kRankKept), points.size());
}
