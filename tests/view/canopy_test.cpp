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

namespace {
// One tree: a trunk batch (opaque) and a crown batch (cutout) at LOD 0, a far card (cutout) at
// LOD 1 whose box is the whole tree.
struct OneTree {
  std::vector<pack::Batch> batches;
  std::vector<pack::Material> materials;
  std::vector<pack::Mesh> meshes;
  OneTree() {
    materials.resize(2);
    materials[0].alpha_mode = uint8_t(pack::AlphaMode::Opaque);
    materials[1].alpha_mode = uint8_t(pack::AlphaMode::Cutout);
    batches.push_back(batch_with_bounds({-0.2f, 0, -0.2f}, {0.2f, 4, 0.2f}));  // trunk
    batches.push_back(batch_with_bounds({-2, 3, -2}, {2, 7, 2}));            // leaves
    batches.push_back(batch_with_bounds({-2, 0, -2}, {2, 7, 2}));            // far card
    batches[1].material = batches[2].material = 1;
    batches[2].lod = 1;
    pack::Mesh m{};
    m.first_batch = 0;
    m.batch_count = 3;
    m.lod_count = 2;
    meshes.push_back(m);
  }
};

pack::Instance placed(float x, float y, float z, float scale) {
  pack::Instance in{};
  const float t[12] = {scale, 0, 0, x, 0, scale, 0, y, 0, 0, scale, z};
  std::copy(t, t + 12, in.transform);
  in.bounds.min[0] = x - 2 * scale, in.bounds.min[1] = y, in.bounds.min[2] = z - 2 * scale;
  in.bounds.max[0] = x + 2 * scale, in.bounds.max[1] = y + 7 * scale, in.bounds.max[2] = z + 2 * scale;
  return in;
}

float shade_at(const ForestShade& s, glm::vec2 xz, int channel = 0) {
  const glm::ivec2 i = glm::ivec2((xz - s.origin) / s.cell);
  return s.texels[size_t(i.y) * size_t(s.width) + size_t(i.x)][channel];
}
}  // namespace

TEST(ForestShade, EachInstancePlacesItsMeshsFinestCrown) {
  const OneTree tree;
  const std::vector<pack::Instance> instances{placed(10, 1, -5, 2.0f)};
  const auto crowns = crowns_of(pack::PackKind::Trees, instances, tree.meshes, tree.batches, tree.materials);
  ASSERT_EQ(crowns.size(), 1u);
  // The leaves' box (3..7 m, 2 m round), not the far card's, scaled by 2 and moved.
  EXPECT_FLOAT_EQ(crowns[0].xz.x, 10.0f);
  EXPECT_FLOAT_EQ(crowns[0].xz.y, -5.0f);
  EXPECT_FLOAT_EQ(crowns[0].radius, 4.0f);
  EXPECT_FLOAT_EQ(crowns[0].center_y, 1.0f + 2.0f * 5.0f);
  EXPECT_FLOAT_EQ(crowns[0].top_y, 1.0f + 2.0f * 7.0f);
  EXPECT_FLOAT_EQ(crowns[0].foot_y, 1.0f);
  // Static scenery has no crowns, whatever its cutouts.
  EXPECT_TRUE(crowns_of(pack::PackKind::Static, instances, tree.meshes, tree.batches, tree.materials).empty());
}

TEST(ForestShade, AMeshWithoutLeavesOrABadIndexGivesNoCrown) {
  OneTree tree;
  tree.batches[1].material = tree.batches[2].material = 0;  // all opaque: a post, not a tree
  std::vector<pack::Instance> instances{placed(0, 0, 0, 1.0f)};
  EXPECT_TRUE(crowns_of(pack::PackKind::Trees, instances, tree.meshes, tree.batches, tree.materials).empty());
  const OneTree good;
  instances[0].mesh = 7;  // no such mesh
  EXPECT_TRUE(crowns_of(pack::PackKind::Trees, instances, good.meshes, good.batches, good.materials).empty());
}

TEST(ForestShade, TheGroundUnderACrownSeesLessSkyThanTheGroundBesideIt) {
  const Crown c{{0.0f, 0.0f}, 2.0f, 5.0f, 7.0f, 0.0f};
  const ForestShade s = forest_shade(std::span(&c, 1), 0.5f);
  ASSERT_FALSE(s.empty());
  const float under = shade_at(s, {0.1f, 0.1f}), near = shade_at(s, {4.0f, 0.1f});
  // Straight under a ball of radius 2 at 5 m: sin^2 of its angular radius is 4/25.
  EXPECT_NEAR(under, std::exp(-kCrownDensity * 4.0f / 25.0f), 0.01f);
  EXPECT_GT(near, under);
  EXPECT_LT(near, 1.0f);
  // Round the tree alike, and the heights: the ground at its foot, the canopy's top.
  EXPECT_NEAR(shade_at(s, {-4.0f, 0.1f}), near, 0.01f);
  EXPECT_NEAR(shade_at(s, {0.1f, 0.1f}, 1), 0.0f, 1e-4f);
  EXPECT_NEAR(shade_at(s, {0.1f, 0.1f}, 2), 7.0f, 1e-4f);
  // Its corner texels lie beyond its reach: open, with nothing overhead.
  EXPECT_EQ(s.texels.front(), glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(s.texels.back(), glm::vec3(1.0f, 0.0f, 0.0f));
}

TEST(ForestShade, AStandIsDarkerThanOneTreeAndTheGridStaysBounded) {
  std::vector<Crown> stand;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) stand.push_back(Crown{{4.0f * float(i), 4.0f * float(j)}, 2.0f, 5.0f, 7.0f, 0.0f});
  const ForestShade one = forest_shade(std::span(stand.data() + stand.size() / 2, 1), 0.5f);
  const ForestShade many = forest_shade(stand, 0.5f);
  EXPECT_LT(shade_at(many, {0.1f, 0.1f}), shade_at(one, {0.1f, 0.1f}) - 0.1f);
  EXPECT_GT(shade_at(many, {0.1f, 0.1f}), 0.0f);
  // A forest kilometres wide gets coarser texels, not a bigger grid.
  std::vector<Crown> wide{stand[0], stand[1]};
  wide[1].xz = {3000.0f, 2000.0f};
  const ForestShade w = forest_shade(wide, 1.0f, 128);
  EXPECT_LE(w.width, 128);
  EXPECT_LE(w.height, 128);
  EXPECT_GT(w.cell, 20.0f);
  EXPECT_TRUE(forest_shade({}, 1.0f).empty());
}

TEST(Canopy, ATrunkStandsInItsLevelsCrownAndNothingElseDoes) {
  OneTree tree;
  // A second trunk at LOD 1, where the far card is the only cutout.
  tree.batches.push_back(batch_with_bounds({-0.2f, 0, -0.2f}, {0.2f, 4, 0.2f}));
  tree.batches[3].lod = 1;
  tree.meshes[0].batch_count = 4;
  const auto parts = batch_crowns(pack::PackKind::Trees, tree.meshes, tree.batches, tree.materials);
  ASSERT_EQ(parts.size(), 4u);
  // The LOD 0 trunk takes the LOD 0 leaves' box (3..7 m, 2 m round), not the far card's.
  EXPECT_EQ(parts[0].part, CrownPart::Trunk);
  EXPECT_FLOAT_EQ(parts[0].box.center.y, 5.0f);
  EXPECT_FLOAT_EQ(parts[0].box.inv_radius, 0.5f);
  EXPECT_FLOAT_EQ(parts[0].box.inv_half_height, 0.5f);
  // The leaves and the far card keep their own boxes.
  EXPECT_EQ(parts[1].part, CrownPart::Leaves);
  EXPECT_FLOAT_EQ(parts[1].box.center.y, 5.0f);
  EXPECT_EQ(parts[2].part, CrownPart::Leaves);
  EXPECT_FLOAT_EQ(parts[2].box.center.y, 3.5f);
  // The LOD 1 trunk takes the finest crown's box too, not the far card's (the whole tree).
  EXPECT_EQ(parts[3].part, CrownPart::Trunk);
  EXPECT_FLOAT_EQ(parts[3].box.center.y, 5.0f);
  // The static scenery and the balloon have no crowns and no trunks.
  for (const pack::PackKind kind : {pack::PackKind::Static, pack::PackKind::Balloon})
    for (const BatchCrown& c : batch_crowns(kind, tree.meshes, tree.batches, tree.materials)) EXPECT_EQ(c.part, CrownPart::None);
}

TEST(Canopy, AMeshWithoutLeavesHasNoTrunkAndABadMaterialIsNeither) {
  OneTree tree;
  tree.batches[1].material = tree.batches[2].material = 0;  // all opaque: a post, not a tree
  for (const BatchCrown& c : batch_crowns(pack::PackKind::Trees, tree.meshes, tree.batches, tree.materials))
    EXPECT_EQ(c.part, CrownPart::None);
  OneTree bad;
  bad.batches[0].material = 9;  // no such material
  bad.meshes[0].batch_count = 99;  // past the batches
  pack::Mesh beyond{};
  beyond.first_batch = 50;  // wholly past them
  beyond.batch_count = 2;
  bad.meshes.push_back(beyond);
  const auto parts = batch_crowns(pack::PackKind::Trees, bad.meshes, bad.batches, bad.materials);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].part, CrownPart::None);
  EXPECT_EQ(parts[1].part, CrownPart::Leaves);
  EXPECT_EQ(parts[2].part, CrownPart::Leaves);
}
