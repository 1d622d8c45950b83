// Which batches get the crown's shading (mesh.vert's canopy_openness), and the box it is given.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/canopy.h"

using namespace meadow;
using namespace meadow::view;

namespace {
pack::Batch batch_with_bounds(glm::vec3 lo, glm::vec3 hi) {
  pack::Batch b{};
  for (int c = 0; c < 3; ++c) {
    b.bounds.min[c] = lo[c];
    b.bounds.max[c] = hi[c];
  }
  return b;
}
}  // namespace

TEST(Canopy, ATreesCutoutBatchIsACrownOfItsOwnBox) {
  const pack::Batch leaves = batch_with_bounds({-2, 3, -1.5f}, {2, 9, 1.5f});
  const auto crown = canopy_of(pack::PackKind::Trees, leaves, pack::AlphaMode::Cutout);
  ASSERT_TRUE(crown.has_value());
  EXPECT_FLOAT_EQ(crown->center.x, 0.0f);
  EXPECT_FLOAT_EQ(crown->center.y, 6.0f);
  EXPECT_FLOAT_EQ(crown->center.z, 0.0f);
  EXPECT_FLOAT_EQ(crown->inv_radius, 0.5f);       // the wider of the two horizontal half extents
  EXPECT_FLOAT_EQ(crown->inv_half_height, 1.0f / 3.0f);
}

TEST(Canopy, TrunksStaticCutoutsAndTheBalloonAreNot) {
  const pack::Batch b = batch_with_bounds({-1, 0, -1}, {1, 4, 1});
  EXPECT_FALSE(canopy_of(pack::PackKind::Trees, b, pack::AlphaMode::Opaque));    // a trunk
  EXPECT_FALSE(canopy_of(pack::PackKind::Static, b, pack::AlphaMode::Cutout));   // grass blades
  EXPECT_FALSE(canopy_of(pack::PackKind::Balloon, b, pack::AlphaMode::Cutout));
  EXPECT_FALSE(canopy_of(pack::PackKind::Trees, b, pack::AlphaMode::Blend));
}

TEST(Canopy, AFlatOrBrokenBoxIsNoCrown) {
  EXPECT_FALSE(canopy_of(pack::PackKind::Trees, batch_with_bounds({-1, 2, -1}, {1, 2, 1}), pack::AlphaMode::Cutout));
  EXPECT_FALSE(canopy_of(pack::PackKind::Trees, batch_with_bounds({0, 0, 0}, {0, 3, 0}), pack::AlphaMode::Cutout));
  EXPECT_FALSE(canopy_of(pack::PackKind::Trees, batch_with_bounds({-1, NAN, -1}, {1, 3, 1}), pack::AlphaMode::Cutout));
  EXPECT_FALSE(canopy_of(pack::PackKind::Trees, batch_with_bounds({1, 0, 1}, {-1, 3, -1}), pack::AlphaMode::Cutout));
}
