// Which surfaces the reflection pass mirrors the world in (runtime/reflectors.h), from pack
// tables made up here: no GL.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "runtime/reflectors.h"
#include "runtime/runtime.h"

using namespace meadow;
using namespace meadow::view;

namespace {

pack::Material material(float shininess, pack::AlphaMode mode = pack::AlphaMode::Opaque) {
  pack::Material m{};
  m.shininess = shininess;
  m.alpha_mode = uint8_t(mode);
  return m;
}

pack::Batch batch(uint32_t material, glm::vec3 lo, glm::vec3 hi, uint32_t lod = 0) {
  pack::Batch b{};
  b.material = material;
  b.lod = lod;
  for (int i = 0; i < 3; ++i) {
    b.bounds.min[i] = lo[i];
    b.bounds.max[i] = hi[i];
  }
  return b;
}

// One mesh a batch, none instanced.
std::vector<Reflector> found(const std::vector<pack::Batch>& batches, const std::vector<pack::Material>& materials,
                             std::vector<bool> instanced = {}) {
  std::vector<pack::Mesh> meshes(batches.size());
  for (size_t i = 0; i < meshes.size(); ++i) {
    meshes[i].first_batch = uint32_t(i);
    meshes[i].batch_count = 1;
  }
  if (instanced.empty()) instanced.assign(meshes.size(), false);
  return find_reflectors(meshes, batches, materials, instanced);
}

}  // namespace

TEST(Reflectors, ALevelGlossySurfaceIsAMirrorAndItsTilesMakeOne) {
  // The lake, in two tiles at one height (within a centimetre), and the meadow around it.
  const std::vector<pack::Material> materials = {material(810), material(20)};
  const auto mirrors = found({batch(0, {-10, 0.298f, 9}, {0, 0.302f, 25}), batch(0, {0, 0.3f, 9}, {6, 0.305f, 25}),
                              batch(1, {-50, 0, -50}, {50, 0, 50})},
                             materials);
  ASSERT_EQ(mirrors.size(), 1u);
  EXPECT_NEAR(mirrors[0].height, 0.3f, 0.01f);
  EXPECT_EQ(mirrors[0].lo.x, -10.0f);
  EXPECT_EQ(mirrors[0].hi.x, 6.0f);
}

TEST(Reflectors, RoughTiltedSmallCutoutInstancedAndCoarseSurfacesAreNot) {
  const std::vector<pack::Material> materials = {material(810), material(400), material(810, pack::AlphaMode::Cutout)};
  EXPECT_TRUE(found({batch(1, {0, 0, 0}, {10, 0, 10})}, materials).empty()) << "rougher than Blender's 0.25";
  EXPECT_TRUE(found({batch(0, {0, 0, 0}, {10, 0.5f, 10})}, materials).empty()) << "not level";
  EXPECT_TRUE(found({batch(0, {0, 0, 0}, {1, 0, 10})}, materials).empty()) << "a strip under 2 m across";
  EXPECT_TRUE(found({batch(2, {0, 0, 0}, {10, 0, 10})}, materials).empty()) << "cut out";
  EXPECT_TRUE(found({batch(0, {0, 0, 0}, {10, 0, 10})}, materials, {true}).empty()) << "placed by instances";
  EXPECT_TRUE(found({batch(0, {0, 0, 0}, {10, 0, 10}, 1)}, materials).empty()) << "a coarser LOD of a mesh";
  EXPECT_EQ(found({batch(0, {0, 0, 0}, {10, 0, 10}), batch(0, {0, 2, 0}, {10, 2, 10})}, materials).size(), 2u)
      << "two heights, two mirrors";
}

TEST(Reflectors, TheViewReflectsTheNearestMirrorInItsFrustumThatItIsAbove) {
  const Reflector near_pond{0.0f, {-5, 0, -5}, {5, 0, 5}}, far_lake{1.0f, {-5, 1, 95}, {5, 1, 105}};
  const std::vector<Reflector> mirrors = {far_lake, near_pond};
  const glm::mat4 proj = camera_projection(glm::radians(60.0f), 1.5f, 0.1f, 3000.0f);
  auto looking = [&](glm::vec3 eye, glm::vec3 at) { return Frustum::from(proj * glm::lookAt(eye, at, {0, 1, 0})); };
  // From above the pond looking along +z, both are in view: the pond is nearer.
  auto seen = choose_reflector(mirrors, looking({0, 5, -10}, {0, 0, 100}), {0, 5, -10});
  ASSERT_TRUE(seen);
  EXPECT_EQ(seen->height, 0.0f);
  // Looking away from both (along -z), neither.
  EXPECT_FALSE(choose_reflector(mirrors, looking({0, 5, -10}, {0, 0, -100}), {0, 5, -10}));
  // Below the lake's plane (and in it, within a hand's width) it is not mirrored from there.
  seen = choose_reflector(std::vector<Reflector>{far_lake}, looking({0, 0.5f, 50}, {0, 1, 100}), {0, 0.5f, 50});
  EXPECT_FALSE(seen);
  seen = choose_reflector(std::vector<Reflector>{far_lake}, looking({0, 1.05f, 50}, {0, 1, 100}), {0, 1.05f, 50});
  EXPECT_FALSE(seen);
}

TEST(Reflectors, TheMirrorMatrixFlipsHeightsAboutThePlane) {
  const glm::mat4 m = mirror_matrix(0.3f);
  const glm::vec4 p = m * glm::vec4(2, 5, -3, 1);
  EXPECT_FLOAT_EQ(p.x, 2);
  EXPECT_NEAR(p.y, 0.6f - 5.0f, 1e-6f);
  EXPECT_FLOAT_EQ(p.z, -3);
  const glm::vec4 on = m * glm::vec4(7, 0.3f, 1, 1);
  EXPECT_NEAR(on.y, 0.3f, 1e-6f) << "the plane stays where it is";
  EXPECT_LT(glm::determinant(m), 0.0f) << "a mirror turns the winding";
}
