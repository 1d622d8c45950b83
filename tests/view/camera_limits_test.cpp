// The free-flight camera stays in the world (#13): inside the scene's box, under its ceiling,
// and its clearance above the ground. Without OpenGL.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/runtime.h"

using namespace meadow;
using namespace meadow::view;

namespace {

InputState holding(std::initializer_list<Key> keys) {
  InputState in;
  for (Key k : keys) in.held[int(k)] = true;
  return in;
}

// A 5x4 ground sloping along x (y = 0.5 * x), sample every 2 m from (-4, -3): x -4..4, z -3..3.
Heightfield slope() {
  pack::GroundGrid g{{-4, -3}, 2, 5, 4, -2, 2, 0};
  std::vector<float> h;
  for (uint32_t r = 0; r < g.rows; ++r)
    for (uint32_t c = 0; c < g.columns; ++c) h.push_back(0.5f * (-4.0f + 2.0f * float(c)));
  return Heightfield(g, h);
}

CameraLimits box_and_slope() {
  CameraLimits l;
  l.box = std::pair{glm::vec3(-10, -5, -8), glm::vec3(10, 20, 8)};
  l.clearance = 1.5f;
  l.ground = slope();
  return l;
}

// Free flight for `seconds` holding `keys`, each frame clamped as the viewer does.
void fly(Camera& cam, std::initializer_list<Key> keys, float seconds, const CameraLimits& limits) {
  MotionSettings m;
  m.move_speed = 6;
  ViewState s;
  const InputState in = holding(keys);
  for (int frame = 0; frame < int(std::lround(seconds * 60)); ++frame) {
    apply_motion(in, s, m, 1.0f / 60, cam);
    cam.set_position(clamp_to_limits(cam.position(), limits));
  }
}

}  // namespace

TEST(CameraLimits, FlyingDownIntoTheGroundStopsClearanceAboveIt) {
  const CameraLimits l = box_and_slope();
  Camera cam({2, 8, 0}, {2, 8, -5});
  fly(cam, {Key::R}, 5, l);  // 30 m down: far into the ground
  EXPECT_NEAR(cam.position().y, 0.5f * 2 + 1.5f, 1e-4f) << "the ground at x 2 is 1 m, the clearance 1.5 m";
  EXPECT_NEAR(cam.position().x, 2.0f, 1e-4f);
  EXPECT_NEAR(cam.position().z, 0.0f, 1e-4f);
  // Flying forward and down along the slope, the eye follows the ground up.
  Camera walk({-3, 0, 0}, {10, 0, 0});
  fly(walk, {Key::W, Key::R}, 1, l);
  EXPECT_NEAR(walk.position().x, 3.0f, 1e-3f);
  EXPECT_NEAR(walk.position().y, 0.5f * 3 + 1.5f, 1e-3f);
}

TEST(CameraLimits, FlyingPastEachEdgeAndThroughTheCeilingIsHeldAtTheBound) {
  const CameraLimits l = box_and_slope();
  struct Flight {
    glm::vec3 look;  // from (0, 10, 0)
    std::initializer_list<Key> keys;
    int axis;
    float bound;
  };
  const Flight flights[] = {
      {{1, 10, 0}, {Key::W}, 0, 10},     {{-1, 10, 0}, {Key::W}, 0, -10}, {{0, 10, 1}, {Key::W}, 2, 8},
      {{0, 10, -1}, {Key::W}, 2, -8},    {{1, 10, 0}, {Key::E}, 1, 20},   {{1, 10, 0}, {Key::D}, 2, 8},
  };
  for (const Flight& f : flights) {
    Camera cam({0, 10, 0}, f.look);
    fly(cam, f.keys, 10, l);  // 60 m: far past any bound
    EXPECT_FLOAT_EQ(cam.position()[f.axis], f.bound) << "axis " << f.axis << " to " << f.bound;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(cam.position()[a], l.box->first[a]);
      EXPECT_LE(cam.position()[a], l.box->second[a]);
    }
  }
  // Below the box's floor where there is no ground: held at the floor.
  Camera low({-9, 0, 7}, {-9, 0, 0});
  fly(low, {Key::R}, 10, l);
  EXPECT_FLOAT_EQ(low.position().y, -5.0f);
}

TEST(CameraLimits, HeightsAreBilinearBetweenSamples) {
  // Four samples of different heights: the middle is their mean, an edge the mean of its two.
  pack::GroundGrid g{{10, 20}, 4, 2, 2, 0, 8, 0};
  const Heightfield h(g, std::vector<float>{0, 4, 2, 8});  // (10,20)=0 (14,20)=4 (10,24)=2 (14,24)=8
  ASSERT_TRUE(h.height_at(12, 22));
  EXPECT_FLOAT_EQ(*h.height_at(12, 22), 3.5f);
  EXPECT_FLOAT_EQ(*h.height_at(12, 20), 2.0f);
  EXPECT_FLOAT_EQ(*h.height_at(10, 22), 1.0f);
  EXPECT_FLOAT_EQ(*h.height_at(13, 23), (0 * 0.25f + 4 * 0.75f) * 0.25f + (2 * 0.25f + 8 * 0.75f) * 0.75f);
  EXPECT_FLOAT_EQ(*h.height_at(14, 24), 8.0f) << "the far corner is inside";
  EXPECT_FLOAT_EQ(*h.height_at(10, 20), 0.0f);
  // On a larger grid, between samples of the second row and column.
  const Heightfield s = slope();
  EXPECT_FLOAT_EQ(*s.height_at(1.3f, 1.7f), 0.65f);
}

TEST(CameraLimits, OutsideTheHeightfieldOrOverNoGroundOnlyTheBoxApplies) {
  const Heightfield s = slope();
  EXPECT_FALSE(s.height_at(4.01f, 0)) << "past the last column";
  EXPECT_FALSE(s.height_at(0, -3.01f)) << "before the first row";
  EXPECT_FALSE(s.height_at(std::nanf(""), 0));
  CameraLimits l = box_and_slope();
  EXPECT_FLOAT_EQ(clamp_to_limits({6, -4, 0}, l).y, -4.0f) << "no ground at x 6: the box alone";

  // A hole: one sample without ground takes the ground away from the cells around it.
  pack::GroundGrid g{{0, 0}, 1, 3, 3, 0, 0, 0};
  std::vector<float> h(9, 0.0f);
  h[4] = pack::kNoGround;  // the middle
  l.ground = Heightfield(g, h);
  EXPECT_FALSE(l.ground.height_at(0.5f, 0.5f));
  EXPECT_FLOAT_EQ(clamp_to_limits({0.5f, -3, 0.5f}, l).y, -3.0f);
  EXPECT_FALSE(l.ground.height_at(1.5f, 1.5f));
}

TEST(CameraLimits, WithoutAHeightfieldTheBoxAloneAndWithoutEitherNothing) {
  CameraLimits l;
  l.box = std::pair{glm::vec3(-1, 0, -1), glm::vec3(1, 3, 1)};
  EXPECT_EQ(clamp_to_limits({0.5f, -7, 0.25f}, l), glm::vec3(0.5f, 0, 0.25f)) << "the box's floor, not a ground";
  EXPECT_EQ(clamp_to_limits({5, 9, -5}, l), glm::vec3(1, 3, -1));
  const CameraLimits none;
  EXPECT_EQ(clamp_to_limits({500, -90, 7}, none), glm::vec3(500, -90, 7));
}

TEST(CameraLimits, TheGroundWinsWhereItRisesToTheCeiling) {
  CameraLimits l = box_and_slope();
  l.box->second.y = 2.0f;  // the slope plus 1.5 m reaches 2 m at x 1
  EXPECT_FLOAT_EQ(clamp_to_limits({4, 10, 0}, l).y, 0.5f * 4 + 1.5f);
  EXPECT_FLOAT_EQ(clamp_to_limits({-4, 10, 0}, l).y, 2.0f);
}

TEST(CameraLimits, TheScenePacksBoundsSetTheBoxAndClearance) {
  CameraLimits l;
  const pack::CameraBounds box{{-48, -5, -48}, {48, 95, 48}, 2.5f, pack::kCameraBox};
  l.set_bounds(&box);
  ASSERT_TRUE(l.box);
  EXPECT_EQ(l.box->second, glm::vec3(48, 95, 48));
  EXPECT_FLOAT_EQ(l.clearance, 2.5f);
  const pack::CameraBounds open{{0, 0, 0}, {0, 0, 0}, 0.5f, 0};
  l.set_bounds(&open);
  EXPECT_FALSE(l.box);
  EXPECT_FLOAT_EQ(l.clearance, 0.5f);
  l.set_bounds(nullptr);
  EXPECT_FALSE(l.box);
  EXPECT_FLOAT_EQ(l.clearance, 1.0f);
}
