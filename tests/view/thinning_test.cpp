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

TEST(Thinning, ACrowdKeepsAFewTreesPerRankAndTheFirstListedFirst) {
  // 100 trees within 0.5 m of one spot: every one is close to every other.
  std::vector<pack::Instance> crowd;
  for (int i = 0; i < 100; ++i) crowd.push_back(tree_at(0.05f * float(i % 10), 0.05f * float(i / 10)));
  const auto ranks = thinning_ranks(crowd);
  size_t total = 0;  // of rank r or lower: kThinKeep[r] of the crowd
  for (size_t r = 0; r < kThinKeep.size(); ++r) {
    total += count_rank(ranks, uint8_t(r));
    EXPECT_EQ(total, kThinKeep[r]) << "rank " << r;
  }
  EXPECT_EQ(count_rank(ranks, kThinRanks - 1), crowd.size() - total);
  // Among crowns of one size the ranks follow the order listed: the first are kept the farthest.
  for (size_t i = 0; i < kThinKeep[0]; ++i) EXPECT_EQ(ranks[i], 0) << i;
  EXPECT_TRUE(std::is_sorted(ranks.begin(), ranks.end()));
}

TEST(Thinning, ACrowdKeepsItsLargestCrownsFarthest) {
  // Trees at one spot, as many with a crown twice the others' as rank 0 keeps, among them.
  const size_t every = 5, count = every * kThinKeep[0];
  std::vector<pack::Instance> crowd;
  for (size_t i = 0; i < count; ++i) crowd.push_back(tree_at(0.01f * float(i), 0, i % every == every - 1 ? 4.0f : 2.0f));
  const auto ranks = thinning_ranks(crowd);
  for (size_t i = every - 1; i < count; i += every) EXPECT_EQ(ranks[i], 0) << "the large crown " << i;
  EXPECT_EQ(count_rank(ranks, 0), kThinKeep[0]);
}

TEST(Thinning, ClosenessIsMeasuredInTheCrownsOwnSize) {
  // Twelve trees 1 m apart in a row: small crowns (0.5 m) stand apart, big ones (20 m) crowd.
  std::vector<pack::Instance> small, big;
  for (int i = 0; i < 12; ++i) {
    small.push_back(tree_at(float(i), 0, 0.5f));
    big.push_back(tree_at(float(i), 0, 20.0f));
  }
  EXPECT_EQ(count_rank(thinning_ranks(small), 0), small.size());
  EXPECT_EQ(count_rank(thinning_ranks(big), 0), kThinKeep[0]);
}

TEST(Thinning, NearTreesAreAllDrawnAndFarFormsOnlyTheSpreadOutOnes) {
  EXPECT_EQ(ranks_drawn(0), kThinRanks - 1);  // whole trees: every rank
  EXPECT_LT(ranks_drawn(1), ranks_drawn(0));
  EXPECT_LT(ranks_drawn(2), ranks_drawn(1));
  EXPECT_EQ(ranks_drawn(3), ranks_drawn(2));
  EXPECT_LE(kThinShadowRank, ranks_drawn(2));  // shadows take no more of a crowd than far forms
}

TEST(Thinning, NoTreesAndSizelessTreesAreHandled) {
  EXPECT_TRUE(thinning_ranks({}).empty());
  std::vector<pack::Instance> points(5, tree_at(0, 0, 0.0f));
  const auto ranks = thinning_ranks(points);
  EXPECT_EQ(count_rank(ranks, 0), points.size());
}
