// Which lamps cast shadows and when their maps are redrawn (runtime/lamp_shadows.h), and the
// cube's six views: no GL.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <vector>

#include "runtime/lamp_shadows.h"
#include "runtime/thinning.h"
#include "runtime/runtime.h"

using namespace meadow::view;

namespace {

// A camera at the origin looking down -z, out to 200 m.
const Frustum kCamera = Frustum::from(glm::perspectiveRH_ZO(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 200.0f) *
                                    glm::lookAt(glm::vec3(0), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0)));

const std::span<const Frustum> kView(&kCamera, 1);

LampInView lamp(float x, float z, float range = 10.0f) { return {glm::vec3(x, 3, z), range, false, false}; }

int due_count(const LampShadowPlan& p) {
  int n = 0;
  for (bool d : p.due) n += d;
  return n;
}

}  // namespace

TEST(LampShadows, EachFaceSeesItsOwnSixthOfTheWorldAsAGlCubeMapReadsIt) {
  const glm::vec3 at(5, 2, -3);
  const std::array<glm::mat4, 6> views = lamp_cube_views(at, 10.0f);
  // GL's cube map faces: the major axis picks the face; s and t (here clip x and y, -1..1)
  // follow the spec's table (OpenGL 4.5, 8.13).
  const struct {
    glm::vec3 dir;
    float s, t;  // expected clip x, y
  } cases[] = {
      {{1, 0.5f, 0.25f}, -0.25f, -0.5f}, {{-1, 0.5f, 0.25f}, 0.25f, -0.5f}, {{0.25f, 1, 0.5f}, 0.25f, 0.5f},
      {{0.25f, -1, 0.5f}, 0.25f, -0.5f}, {{0.25f, 0.5f, 1}, 0.25f, -0.5f}, {{0.25f, 0.5f, -1}, -0.25f, -0.5f},
  };
  for (int f = 0; f < 6; ++f) {
    const glm::vec4 c = views[size_t(f)] * glm::vec4(at + 4.0f * cases[f].dir, 1.0f);
    EXPECT_NEAR(c.x / c.w, cases[f].s, 1e-4) << "face " << f;
    EXPECT_NEAR(c.y / c.w, cases[f].t, 1e-4) << "face " << f;
    EXPECT_GT(c.z / c.w, 0.0f) << "in front of face " << f;
    EXPECT_LT(c.z / c.w, 1.0f) << "within the range, face " << f;
  }
  // Beyond the range along the axis: past the far plane.
  const glm::vec4 far = views[0] * glm::vec4(at + glm::vec3(11, 0, 0), 1.0f);
  EXPECT_GT(far.z / far.w, 1.0f);
}

TEST(LampShadows, OnlyLampsWhoseRangeMeetsTheViewGetMapsNearestFirst) {
  std::array<LampLayer, kLampShadows> layers{};
  // Behind the camera, out of range of the view; then six ahead at growing distances.
  std::vector<LampInView> lamps = {lamp(0, 40), lamp(0, -60), lamp(0, -20), lamp(0, -100), lamp(0, -30), lamp(0, -50), lamp(0, -40)};
  const LampShadowPlan p = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 1);
  EXPECT_EQ(p.layer[0], -1) << "behind the camera";
  // The four nearest ahead: at -20, -30, -40, -50.
  for (int i : {2, 4, 6, 5}) EXPECT_GE(p.layer[size_t(i)], 0) << i;
  for (int i : {1, 3}) EXPECT_EQ(p.layer[size_t(i)], -1) << i;
  EXPECT_EQ(due_count(p), 4) << "each new map is drawn";
}

TEST(LampShadows, AMapIsRedrawnOnlyWhenSomethingInItsRangeMovesOrTheSceneChanges) {
  std::array<LampLayer, kLampShadows> layers{};
  std::vector<LampInView> lamps = {lamp(0, -20), lamp(5, -30)};
  EXPECT_EQ(due_count(plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 1)), 2);
  LampShadowPlan p = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 2);
  EXPECT_EQ(due_count(p), 0) << "nothing moved";
  const int second = p.layer[1];
  lamps[1].moved = true;  // the balloon passed it
  p = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 3);
  EXPECT_EQ(due_count(p), 1);
  EXPECT_TRUE(p.due[size_t(second)]);
  EXPECT_EQ(p.layer[1], second) << "a lamp keeps its layer";
  lamps[1].moved = false;
  for (LampLayer& l : layers) l.drawn = false;  // a pack came
  EXPECT_EQ(due_count(plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 4)), 2);
}

TEST(LampShadows, SwayingTreesRedrawOneMapAFrameTheOneDrawnLongestAgo) {
  std::array<LampLayer, kLampShadows> layers{};
  std::vector<LampInView> lamps = {lamp(0, -20), lamp(5, -30), lamp(-5, -25)};
  plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 1);
  for (LampInView& l : lamps) l.sways = true;
  std::vector<int> order;
  for (uint64_t frame = 2; frame < 8; ++frame) {
    const LampShadowPlan p = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, frame);
    ASSERT_EQ(due_count(p), 1) << "frame " << frame;
    for (int k = 0; k < kLampShadows; ++k)
      if (p.due[size_t(k)]) order.push_back(k);
  }
  // Round the three in turn.
  EXPECT_EQ(order[0], order[3]);
  EXPECT_EQ(order[1], order[4]);
  EXPECT_EQ(order[2], order[5]);
  EXPECT_NE(order[0], order[1]);
  EXPECT_NE(order[1], order[2]);
  EXPECT_NE(order[0], order[2]);
}

TEST(LampShadows, ALampThatLeavesTheViewKeepsItsMapUntilAnotherNeedsTheLayer) {
  std::array<LampLayer, kLampShadows> layers{};
  std::vector<LampInView> lamps = {lamp(0, -20), lamp(0, 40)};
  const int first = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 1).layer[0];
  ASSERT_GE(first, 0);
  // Turned round: the first lamp is behind, the second ahead.
  const Frustum turned = Frustum::from(glm::perspectiveRH_ZO(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 200.0f) *
                                     glm::lookAt(glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0)));
  const LampShadowPlan p = plan_lamp_shadows(lamps, std::span<const Frustum>(&turned, 1), glm::vec3(0), layers, 2);
  EXPECT_EQ(p.layer[0], -1);
  EXPECT_GE(p.layer[1], 0);
  EXPECT_NE(p.layer[1], first) << "a free layer, not the one holding the first lamp's map";
  // Turned back: the first lamp's map is still drawn.
  const LampShadowPlan again = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 3);
  EXPECT_EQ(again.layer[0], first);
  EXPECT_EQ(due_count(again), 0);
}

TEST(LampShadows, ABoxMeetsALampsRangeByItsNearestPoint) {
  EXPECT_TRUE(in_lamp_range({9, 0, -1}, {12, 1, 1}, glm::vec3(0, 0.5f, 0), 10.0f));
  EXPECT_FALSE(in_lamp_range({7.2f, 7.2f, -1}, {9, 9, 1}, glm::vec3(0, 0, 0), 10.0f)) << "the box's corner is 10.2 m off";
  EXPECT_TRUE(in_lamp_range({-1, -1, -1}, {1, 1, 1}, glm::vec3(0), 0.5f)) << "the lamp inside it";
}

TEST(LampShadows, ARigThatMovesByALampOutOfViewGetsItsMapRedrawnWhenTheLampIsBack) {
  std::array<LampLayer, kLampShadows> layers{};
  std::vector<LampInView> lamps = {lamp(0, -20), lamp(0, 40)};
  const int first = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 1).layer[0];
  const Frustum turned = Frustum::from(glm::perspectiveRH_ZO(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 200.0f) *
                                       glm::lookAt(glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0)));
  lamps[0].moved = true;  // the balloon passes the first lamp while the camera looks away
  plan_lamp_shadows(lamps, std::span<const Frustum>(&turned, 1), glm::vec3(0), layers, 2);
  lamps[0].moved = false;
  const LampShadowPlan back = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 3);
  EXPECT_EQ(back.layer[0], first);
  EXPECT_TRUE(back.due[size_t(first)]) << "its drawing showed the balloon where it was";
}

TEST(LampShadows, TheSameLampsInAnotherOrderKeepTheirLayersAndNeedNoDrawing) {
  std::array<LampLayer, kLampShadows> layers{};
  std::vector<LampInView> lamps = {lamp(0, -20), lamp(5, -30), lamp(-5, -25)};
  const LampShadowPlan p = plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 1);
  // Dusk: a night-only lamp joins the list at its front.
  std::vector<LampInView> more = {lamp(3, -35), lamps[2], lamps[0], lamps[1]};
  const LampShadowPlan q = plan_lamp_shadows(more, kView, glm::vec3(0), layers, 2);
  EXPECT_EQ(q.layer[1], p.layer[2]);
  EXPECT_EQ(q.layer[2], p.layer[0]);
  EXPECT_EQ(q.layer[3], p.layer[1]);
  EXPECT_GE(q.layer[0], 0);
  EXPECT_EQ(due_count(q), 1) << "only the new lamp's map is drawn";
  EXPECT_TRUE(q.due[size_t(q.layer[0])]);
}

TEST(LampShadows, ALampSeenOnlyInTheMirrorCastsShadowsThere) {
  std::array<LampLayer, kLampShadows> layers{};
  std::vector<LampInView> lamps = {lamp(0, 40)};  // behind the camera
  const Frustum mirror = Frustum::from(glm::perspectiveRH_ZO(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 200.0f) *
                                       glm::lookAt(glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0)));
  const Frustum both[] = {kCamera, mirror};
  EXPECT_EQ(plan_lamp_shadows(lamps, kView, glm::vec3(0), layers, 1).layer[0], -1);
  EXPECT_GE(plan_lamp_shadows(lamps, both, glm::vec3(0), layers, 2).layer[0], 0);
}

TEST(LampShadows, OnlyTreesTheMapsDrawMakeALampsMapFollowTheWind) {
  auto tree_at = [](float x, float z) {
    meadow::pack::Instance in{};
    for (int c = 0; c < 3; ++c) {
      in.bounds.min[c] = (c == 0 ? x : c == 2 ? z : 0.0f) - 1.0f;
      in.bounds.max[c] = (c == 0 ? x : c == 2 ? z : 6.0f) + 1.0f;
    }
    return in;
  };
  const std::vector<meadow::pack::Instance> trees = {tree_at(30, 0), tree_at(4, 0), tree_at(-40, 5)};
  const glm::vec3 at(0, 3, 0);
  // Thinning off (no ranks): the tree 4 m away counts; out of range, none does.
  EXPECT_TRUE(casting_trees_in_range(trees, {}, at, 10.0f));
  EXPECT_FALSE(casting_trees_in_range(trees, {}, at, 2.0f));
  // The near tree drawn only whole: no shadow view draws it, so it sways in no lamp's map. (A
  // tree the far cascades leave out, kRankNotFar, still casts in a lamp's.)
  using meadow::view::kRankKept, meadow::view::kRankNotFar, meadow::view::kRankWhole;
  const std::vector<uint8_t> near_thinned = {kRankKept, kRankWhole, kRankKept}, far_thinned = {kRankWhole, kRankKept, kRankWhole};
  EXPECT_TRUE(casting_trees_in_range(trees, std::vector<uint8_t>{kRankWhole, kRankNotFar, kRankWhole}, at, 10.0f));
  EXPECT_FALSE(casting_trees_in_range(trees, near_thinned, at, 10.0f));
  EXPECT_TRUE(casting_trees_in_range(trees, far_thinned, at, 10.0f));
  // A wider range reaches a tree at rank 0 again.
  EXPECT_TRUE(casting_trees_in_range(trees, near_thinned, at, 30.0f));
}
