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
  const glm::mat4 vp = glm::perspective(glm::radians(60.0f), 16.0f / 9.0f, 0.1f, 100.0f) * c.view();
  const Frustum f = Frustum::from(vp);
  EXPECT_TRUE(f.intersects({-1, -1, -11}, {1, 1, -9}));
  EXPECT_FALSE(f.intersects({-1, -1, 9}, {1, 1, 11}));
  EXPECT_FALSE(f.intersects({-1, -1, -211}, {1, 1, -209}));  // past the far plane
  EXPECT_FALSE(f.intersects({40, -1, -11}, {42, 1, -9}));    // far to the right
  EXPECT_TRUE(f.intersects({-50, -50, -20}, {50, 50, 5}));   // around the camera
}

TEST(Lod, CoarserWithDistanceAndNeverPastTheLast) {
  const float fov = glm::radians(60.0f);
  EXPECT_EQ(choose_lod(5, 3, 3, fov), 0u);
  EXPECT_EQ(choose_lod(40, 3, 3, fov), 1u);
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

// ---- Opening sources (no GL) ------------------------------------------------------------

#include <fstream>

#include "runtime/sources.h"

namespace {
std::filesystem::path sources_dir() {
  const auto d = std::filesystem::path(::testing::TempDir()) / "meadow_sources_test";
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
