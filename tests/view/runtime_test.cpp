// The viewer's runtime scene, without OpenGL.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "runtime/runtime.h"

using namespace meadow;
using namespace meadow::view;

namespace {
InputState holding(std::initializer_list<Key> keys) {
  InputState in;
  for (Key k : keys) in.held[int(k)] = true;
  return in;
}
}  // namespace

TEST(Camera, LooksAtItsTarget) {
  Camera c({27, 8, -3.5f}, {0, 2, 0});
  const glm::vec3 want = glm::normalize(glm::vec3(0, 2, 0) - glm::vec3(27, 8, -3.5f));
  EXPECT_NEAR(glm::dot(c.front(), want), 1.0f, 1e-5f);
  EXPECT_NEAR(c.right().y, 0.0f, 1e-6f);
}

TEST(Camera, MovesAtItsSpeedWhateverTheFrameRate) {
  MotionSettings m;
  m.move_speed = 5;
  ViewState s;
  Camera fast({0, 1, 0}, {0, 1, -10}), slow({0, 1, 0}, {0, 1, -10});
  const InputState w = holding({Key::W});
  for (int i = 0; i < 120; ++i) apply_motion(w, s, m, 1.0f / 120, fast);
  for (int i = 0; i < 10; ++i) apply_motion(w, s, m, 1.0f / 10, slow);
  EXPECT_NEAR(fast.position().z, -5.0f, 1e-3f);
  EXPECT_NEAR(slow.position().z, -5.0f, 1e-3f);
}

TEST(Camera, TheOriginalsBindingsMoveAndTurn) {
  MotionSettings m;
  m.move_speed = 2;
  m.turn_speed = 90;
  ViewState s;
  Camera c({0, 1, 0}, {0, 1, -1});
  apply_motion(holding({Key::E}), s, m, 1, c);
  EXPECT_NEAR(c.position().y, 3.0f, 1e-5f);
  apply_motion(holding({Key::R}), s, m, 0.5f, c);
  EXPECT_NEAR(c.position().y, 2.0f, 1e-5f);
  apply_motion(holding({Key::D}), s, m, 1, c);
  EXPECT_NEAR(c.position().x, 2.0f, 1e-5f);  // looking down -Z, right is +X
  apply_motion(holding({Key::A}), s, m, 1, c);
  apply_motion(holding({Key::S}), s, m, 1, c);
  EXPECT_NEAR(c.position().x, 0.0f, 1e-5f);
  EXPECT_NEAR(c.position().z, 2.0f, 1e-5f);
  apply_motion(holding({Key::Right}), s, m, 1, c);  // 90 degrees: now looking down +X
  EXPECT_NEAR(c.front().x, 1.0f, 1e-4f);
  apply_motion(holding({Key::Up}), s, m, 5, c);  // pitch stops short of straight up
  EXPECT_LT(c.pitch(), 89.5f);
  EXPECT_GT(c.front().y, 0.99f);
}

TEST(Camera, MouseLooksOnlyWhileCaptured) {
  MotionSettings m;
  ViewState s;
  Camera c({0, 0, 0}, {0, 0, -1});
  InputState in;
  in.mouse_delta = {100, 0};
  apply_motion(in, s, m, 0.016f, c);
  EXPECT_NEAR(c.front().z, -1.0f, 1e-5f);
  press_key(Key::Tab, s, c);
  ASSERT_TRUE(s.mouse_captured);
  apply_motion(in, s, m, 0.016f, c);
  EXPECT_GT(c.front().x, 0.1f);
}

TEST(Keys, TogglesFollowTheOriginal) {
  ViewState s;
  Camera c({1, 2, 3}, {1, 2, 0});
  press_key(Key::Num1, s, c);
  EXPECT_EQ(s.mode, RenderMode::Wireframe);
  press_key(Key::Num2, s, c);
  EXPECT_EQ(s.mode, RenderMode::Points);
  press_key(Key::Num3, s, c);
  EXPECT_EQ(s.mode, RenderMode::Solid);
  press_key(Key::N, s, c);
  EXPECT_TRUE(s.night);
  press_key(Key::F, s, c);
  EXPECT_TRUE(s.fog);
  const float d = s.fog_density;
  press_key(Key::Num7, s, c);
  EXPECT_GT(s.fog_density, d);
  press_key(Key::Num8, s, c);
  press_key(Key::Num8, s, c);
  EXPECT_LT(s.fog_density, d);
  for (int i = 0; i < 100; ++i) press_key(Key::Num8, s, c);
  EXPECT_EQ(s.fog_density, 0.0f);
  for (int i = 0; i < 1000; ++i) press_key(Key::Num7, s, c);
  EXPECT_EQ(s.fog_density, kMaxFogDensity) << "7 stops at a fog one can still see through";
  press_key(Key::L, s, c);
  EXPECT_FALSE(s.point_lights);
  press_key(Key::H, s, c);
  EXPECT_TRUE(s.overlay);
  press_key(Key::Num5, s, c);
  EXPECT_EQ(s.sun_angle_degrees, -5.0f);
  KeyResult t = press_key(Key::Num0, s, c);
  EXPECT_TRUE(t.tour_toggled);
  EXPECT_TRUE(s.touring);
  KeyResult r = press_key(Key::C, s, c);
  EXPECT_EQ(r.message, "camera 1.000,2.000,3.000:1.000,2.000,2.000");
  EXPECT_FALSE(press_key(Key::W, s, c).handled);
}

TEST(Keys, NamesRoundTrip) {
  for (const char* n : {"W", "tab", "Up", "7", "esc", "H"}) EXPECT_NE(key_from_name(n), Key::Unknown) << n;
  EXPECT_EQ(key_from_name("q"), Key::Unknown);
  EXPECT_EQ(key_from_name(key_name(Key::Num7)), Key::Num7);
}

TEST(Tour, PlaysTheBakedPathAndEnds) {
  std::vector<pack::TourSample> s;
  for (int i = 0; i <= 10; ++i) {
    pack::TourSample t{};
    t.position[0] = float(i);
    t.position[1] = 5;
    t.target[2] = -1;
    t.arc_length = float(i);
    t.time = float(i) * 0.5f;
    s.push_back(t);
  }
  TourPlayer p(s);
  p.start();
  EXPECT_NEAR(p.position().x, 0.0f, 1e-6f);
  EXPECT_TRUE(p.advance(1.25f));
  EXPECT_NEAR(p.position().x, 2.5f, 1e-5f);
  EXPECT_FALSE(p.advance(10.0f));
  EXPECT_NEAR(p.position().x, 10.0f, 1e-5f);
}

TEST(Tour, OwnsTheCameraWhilePlaying) {
  ViewState s;
  s.touring = true;
  Camera c({0, 0, 0}, {0, 0, -1});
  apply_motion(holding({Key::W}), s, MotionSettings{}, 1, c);
  EXPECT_EQ(c.position(), glm::vec3(0));
}

TEST(Paths, LoopingPathsWrapAndOthersHold) {
  std::vector<pack::PathSample> s(4);
  for (int i = 0; i < 4; ++i) {
    s[i].position[0] = float(i) * 10;
    s[i].rotation[3] = 1;
  }
  EXPECT_NEAR(sample_path(s, 2, true, 0.25f).position.x, 5.0f, 1e-5f);
  EXPECT_NEAR(sample_path(s, 2, true, 1.75f).position.x, 15.0f, 1e-5f);   // between the last and the first
  EXPECT_NEAR(sample_path(s, 2, true, 2.25f).position.x, 5.0f, 1e-5f);    // wrapped
  EXPECT_NEAR(sample_path(s, 2, false, 9.0f).position.x, 30.0f, 1e-5f);   // held at the end
}

TEST(Culling, FrustumKeepsWhatIsInFrontAndDropsWhatIsBehind) {
  Camera c({0, 0, 0}, {0, 0, -1});
  const glm::mat4 vp = camera_projection(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 100.0f) * c.view();
  const Frustum f = Frustum::from(vp);
  EXPECT_TRUE(f.intersects({-1, -1, -11}, {1, 1, -9}));
  EXPECT_FALSE(f.intersects({-1, -1, 9}, {1, 1, 11}));
  EXPECT_FALSE(f.intersects({-1, -1, -211}, {1, 1, -209}));  // past the far plane
  EXPECT_TRUE(f.intersects({-1, -1, -101}, {1, 1, -99}));    // across it
  EXPECT_FALSE(f.intersects({40, -1, -11}, {42, 1, -9}));    // far to the right
  EXPECT_TRUE(f.intersects({-50, -50, -20}, {50, 50, 5}));   // around the camera
  // Between the eye and the near plane, in the middle of the view: not drawn, so not kept.
  EXPECT_FALSE(f.intersects({-0.001f, -0.001f, -0.08f}, {0.001f, 0.001f, -0.02f}));
  EXPECT_TRUE(f.intersects({-0.001f, -0.001f, -0.12f}, {0.001f, 0.001f, -0.02f}));
}

TEST(Culling, AnOrthographicFrustumEndsAtItsDepthRange) {
  // The shadow cascades' kind of projection, clip z 0..1 as the renderer's clip control has it.
  const glm::mat4 vp = glm::orthoRH_ZO(-10.0f, 10.0f, -10.0f, 10.0f, 5.0f, 50.0f);
  const Frustum f = Frustum::from(vp);
  EXPECT_TRUE(f.intersects({-1, -1, -6}, {1, 1, -4}));
  EXPECT_FALSE(f.intersects({-1, -1, -4.5f}, {1, 1, -1}));  // nearer than its near end
  EXPECT_FALSE(f.intersects({-1, -1, -60}, {1, 1, -51}));   // past its far end
}

// Depth as the GL pipeline makes it from a world point: the float view-projection matrix times
// the point, then z / w (clip control ZERO_TO_ONE: that is the depth written).
static float depth_of(const glm::mat4& view_proj, const glm::vec3& world) {
  const glm::vec4 c = view_proj * glm::vec4(world, 1.0f);
  return c.z / c.w;
}

TEST(CameraProjection, DepthRunsFromOneAtTheNearPlaneToZeroAtTheFarPlane) {
  const glm::mat4 p = camera_projection(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 3000.0f);
  EXPECT_NEAR(depth_of(p, {0, 0, -0.1f}), 1.0f, 1e-6f);
  EXPECT_NEAR(depth_of(p, {0, 0, -3000.0f}), 0.0f, 1e-9f);
  EXPECT_GT(depth_of(p, {0, 0, -0.09f}), 1.0f);  // nearer than near: clipped
  EXPECT_LT(depth_of(p, {0, 0, -3100.0f}), 0.0f);  // past far: clipped
  // x and y as glm::perspective has them.
  const glm::mat4 g = glm::perspective(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 3000.0f);
  EXPECT_FLOAT_EQ(p[0][0], g[0][0]);
  EXPECT_FLOAT_EQ(p[1][1], g[1][1]);
  EXPECT_EQ(p[2][3], -1.0f);
}

TEST(CameraProjection, SurfacesAFifthOfAMetreApartStayApartInFloatDepthOutToTheFarPlane) {
  // A camera far from the origin, as in a 2-3 km world, looking along a diagonal: the depths
  // come from world positions through the float view-projection, as the vertex shader makes
  // them, and are stored as 32-bit floats. The nearer of two surfaces 0.2 m apart must have
  // the greater depth everywhere from the near plane to the far one (a standard projection
  // gives both the same float from a few hundred metres on).
  const glm::vec3 eye(1400.0f, 60.0f, -900.0f);
  const glm::vec3 dir = glm::normalize(glm::vec3(-0.6f, -0.05f, 0.8f));
  Camera cam(eye, eye + dir);
  const glm::mat4 vp = camera_projection(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 3000.0f) * cam.view();
  int checked = 0;
  for (float d = 0.2f; d < 2999.0f; d = d < 10.0f ? d + 0.1f : d * 1.01f) {
    const float nearer = depth_of(vp, eye + dir * d), farther = depth_of(vp, eye + dir * (d + 0.2f));
    ASSERT_GT(nearer, farther) << "at " << d << " m";
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

TEST(Lod, CoarserWithDistanceAndNeverPastTheLast) {
  const float fov = glm::radians(60.0f);
  EXPECT_EQ(choose_lod(5, 3, 3, fov), 0u);
  EXPECT_EQ(choose_lod(20, 3, 3, fov), 1u);
  EXPECT_EQ(choose_lod(200, 3, 3, fov), 2u);
  EXPECT_EQ(choose_lod(200, 3, 2, fov), 1u);
  EXPECT_EQ(choose_lod(200, 3, 1, fov), 0u);
  uint32_t last = 0;
  for (float d = 1; d < 500; d *= 1.2f) {
    const uint32_t l = choose_lod(d, 3, 3, fov);
    EXPECT_GE(l, last);
    last = l;
  }
}

// Seen from above, a tree that would be drawn as its far form keeps half its triangles instead
// while it is still large in the view; level with the eye, or small, it is its far form.
TEST(Lod, ATreeSeenSteeplyFromAboveKeepsItsCrownWhileItIsLarge) {
  const float fov = glm::radians(60.0f), radius = 5.0f;
  const glm::vec3 tree(0.0f, 5.0f, 0.0f);
  const auto from = [&](float distance, float degrees_down) {
    const float a = glm::radians(degrees_down);
    return lod_seen_from(tree + distance * glm::vec3(std::cos(a), std::sin(a), 0.0f), tree, radius, 3, fov);
  };
  EXPECT_EQ(from(60, 0), 2u);
  EXPECT_EQ(from(60, 15), 2u);
  EXPECT_EQ(from(60, 25), 1u);
  EXPECT_EQ(from(60, 90), 1u);
  EXPECT_EQ(from(90, 45), 1u);
  EXPECT_EQ(from(120, 45), 2u);  // beyond twice the far form's distance: a few pixels either way
  EXPECT_EQ(from(20, 45), 0u);   // nearer, distance decides as before
  EXPECT_EQ(from(40, 45), 1u);
  // From below the crown (a tree up a slope) it is its far form as from the side.
  EXPECT_EQ(from(60, -30), 2u);
  // A mesh with two LODs never gets a third.
  EXPECT_EQ(lod_seen_from(tree + glm::vec3(0.0f, 60.0f, 0.0f), tree, radius, 2, fov), 1u);
  EXPECT_EQ(lod_seen_from(tree + glm::vec3(0.0f, 60.0f, 0.0f), tree, radius, 1, fov), 0u);
}

// A tree of the default scene (a bounding sphere of about 5 m) under the viewer's 60 degree view:
// full detail close by, then half its triangles, then from about 50 m its far form (the
// crossed pair that LOD 2 is when the prototype has one), which is what a forest on the
// valley's flanks is drawn with.
TEST(Lod, ATreeTurnsToItsFarFormAtAFewDozenMetres) {
  const float fov = glm::radians(60.0f), radius = 5.0f;
  EXPECT_EQ(choose_lod(15, radius, 3, fov), 0u);
  EXPECT_EQ(choose_lod(28, radius, 3, fov), 0u);
  EXPECT_EQ(choose_lod(35, radius, 3, fov), 1u);
  EXPECT_EQ(choose_lod(45, radius, 3, fov), 1u);
  EXPECT_EQ(choose_lod(50, radius, 3, fov), 2u);
  EXPECT_EQ(choose_lod(250, radius, 3, fov), 2u);
  // The choice follows the projected size: a tree twice as big switches twice as far away,
  // and a narrower view (a zoom) keeps detail further out.
  EXPECT_EQ(choose_lod(56, 2 * radius, 3, fov), 0u);
  EXPECT_EQ(choose_lod(45, radius, 3, glm::radians(30.0f)), 0u);
}

// ---- Opening sources (no GL) ------------------------------------------------------------

#include <fstream>

#include "runtime/sources.h"

namespace {
// A folder of the running test's own: ctest runs the tests of this file side by side.
std::filesystem::path sources_dir() {
  const auto d = std::filesystem::path(::testing::TempDir()) /
                 (std::string("meadow_sources_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d / "packs");
  std::filesystem::create_directories(d / "export");
  std::ofstream(d / "packs" / "scene.mpk") << "x";
  std::ofstream(d / "export" / "scene.json") << "{}";
  std::ofstream(d / "model.GLB") << "x";
  std::ofstream(d / "notes.txt") << "x";
  return d;
}
}  // namespace

TEST(Sources, PacksOpenAsTheyAreAndSourcesAreCookedIntoTheCache) {
  const auto d = sources_dir();
  const auto cache = d / "cache";
  auto packs = open_target(d / "packs", cache);
  ASSERT_TRUE(packs);
  EXPECT_FALSE(packs->cook);
  EXPECT_EQ(packs->packs, d / "packs");
  auto mpk = open_target(d / "packs" / "scene.mpk", cache);
  ASSERT_TRUE(mpk);
  EXPECT_FALSE(mpk->cook);
  auto glb = open_target(d / "model.GLB", cache);
  ASSERT_TRUE(glb) << "extensions in any case";
  EXPECT_TRUE(glb->cook);
  EXPECT_EQ(glb->packs.parent_path(), cache);
  EXPECT_EQ(glb->packs.filename().string().rfind("model-", 0), 0u) << glb->packs;
  // An export folder (scene.json, no packs yet) cooks its description.
  auto exported = open_target(d / "export", cache);
  ASSERT_TRUE(exported);
  EXPECT_TRUE(exported->cook);
  EXPECT_EQ(exported->path, d / "export" / "scene.json");
  EXPECT_EQ(exported->packs.filename().string().rfind("export-", 0), 0u) << exported->packs;
  EXPECT_FALSE(open_target(d / "notes.txt", cache));
  EXPECT_FALSE(open_target(d / "missing.obj", cache));
}

TEST(Sources, TwoSourcesOfOneNameGetFoldersOfTheirOwnAndOneSourceAlwaysTheSame) {
  const std::filesystem::path cache = "/cache";
  EXPECT_EQ(cache_folder("/a/tree.obj", cache), cache_folder("/a/tree.obj", cache));
  EXPECT_NE(cache_folder("/a/tree.obj", cache), cache_folder("/b/tree.obj", cache));
}

TEST(Sources, TheDropHandlerOpensTheFirstDroppedPathItCan) {
  const auto d = sources_dir();
  auto t = dropped_target({(d / "notes.txt").string(), (d / "missing.obj").string(), (d / "model.GLB").string(),
                           (d / "packs").string()},
                          d / "cache");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->path, d / "model.GLB");
  EXPECT_TRUE(t->cook);
  EXPECT_FALSE(dropped_target({(d / "notes.txt").string()}, d / "cache"));
  EXPECT_FALSE(dropped_target({}, d / "cache"));
}

// The shadow views' draw order (draw_list.cpp): nearest the light first. Along a light that
// travels down and to -x, a box higher up (or farther +x) is reached first, by its corner the
// light meets first; from a lamp, by the distance to the box's nearest point.
TEST(DrawOrder, AlongALightTheBoxItReachesFirstComesFirstAndFromAPointTheNearest) {
  const glm::vec3 down = glm::normalize(glm::vec3(-1.0f, -2.0f, 0.0f));
  const glm::vec3 lo(0.0f), hi(1.0f, 1.0f, 1.0f);
  EXPECT_LT(first_along(down, lo + glm::vec3(0, 5, 0), hi + glm::vec3(0, 5, 0)), first_along(down, lo, hi));
  EXPECT_LT(first_along(down, lo + glm::vec3(3, 0, 0), hi + glm::vec3(3, 0, 0)), first_along(down, lo, hi));
  // The corner reached first: the top one on the +x side, whatever the box's size below it.
  EXPECT_FLOAT_EQ(first_along(down, lo, hi), glm::dot(down, glm::vec3(1, 1, 0)));
  EXPECT_FLOAT_EQ(first_along(down, glm::vec3(0, -10, 0), hi), first_along(down, lo, hi));
  // A light with every component negative, and one along +z.
  const glm::vec3 d = glm::normalize(glm::vec3(-1.0f, -1.0f, -1.0f));
  EXPECT_FLOAT_EQ(first_along(d, lo, hi), glm::dot(d, hi));
  EXPECT_FLOAT_EQ(first_along(glm::vec3(0, 0, 1), lo, hi), 0.0f);

  EXPECT_FLOAT_EQ(distance_to_box(glm::vec3(0.5f), lo, hi), 0.0f);
  EXPECT_FLOAT_EQ(distance_to_box(glm::vec3(4.0f, 0.5f, 0.5f), lo, hi), 3.0f);
  EXPECT_FLOAT_EQ(distance_to_box(glm::vec3(4.0f, 5.0f, 0.5f), lo, hi), 5.0f);
}
