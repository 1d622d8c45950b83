// The ground heightfield (static.mpk) and the camera bounds (scene.mpk): baked from triangles
// built in code, and cooked from scene descriptions through the real driver.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cook_fixture.h"
#include "meadow/cook/ground.h"

using namespace meadow;
using namespace meadow::test;
using cook::CookResult;
using cook::GroundField;

namespace {

// Triangles appended as positions and indices.
struct Soup {
  std::vector<glm::vec3> p;
  std::vector<uint32_t> i;
  void tri(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    const uint32_t n = uint32_t(p.size());
    p.insert(p.end(), {a, b, c});
    i.insert(i.end(), {n, n + 1, n + 2});
  }
  // A quad from four corners in order.
  void quad(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    tri(a, b, c);
    tri(a, c, d);
  }
  // A closed box: its top is ground, its walls are not.
  void box(glm::vec3 lo, glm::vec3 hi) {
    const auto v = [&](int k) { return glm::vec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z); };
    const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (auto& f : faces) quad(v(f[0]), v(f[1]), v(f[2]), v(f[3]));
  }
};

// A sample's height, and where it lies.
float sample(const GroundField& f, uint32_t c, uint32_t r) { return f.heights.at(size_t(r) * f.grid.columns + c); }
glm::vec2 where(const GroundField& f, uint32_t c, uint32_t r) {
  return {f.grid.origin[0] + float(c) * f.grid.cell_size, f.grid.origin[1] + float(r) * f.grid.cell_size};
}

}  // namespace

TEST(GroundBake, ATiltedPlaneIsSampledAtItsHeightEverywhere) {
  Soup s;
  auto y = [](float x, float z) { return 0.5f * x + 0.25f * z - 1.0f; };
  s.quad({0, y(0, 0), 0}, {10, y(10, 0), 0}, {10, y(10, 8), 8}, {0, y(0, 8), 8});
  const GroundField f = cook::bake_ground(s.p, s.i);
  ASSERT_EQ(f.grid.columns, 41u);  // 10 m every 0.25 m
  ASSERT_EQ(f.grid.rows, 33u);
  EXPECT_FLOAT_EQ(f.grid.cell_size, 0.25f);
  EXPECT_FLOAT_EQ(f.grid.origin[0], 0.0f);
  EXPECT_FLOAT_EQ(f.grid.origin[1], 0.0f);
  ASSERT_EQ(f.heights.size(), 41u * 33u);
  for (uint32_t r = 0; r < f.grid.rows; ++r)
    for (uint32_t c = 0; c < f.grid.columns; ++c) {
      const glm::vec2 w = where(f, c, r);
      ASSERT_NEAR(sample(f, c, r), y(w.x, w.y), 1e-4) << "sample " << c << ", " << r << " (the edges included)";
    }
  EXPECT_FLOAT_EQ(f.grid.min_height, -1.0f);
  EXPECT_FLOAT_EQ(f.grid.max_height, 6.0f);
}

TEST(GroundBake, TheHighestSurfaceWinsWallsAreNoGroundAndGapsHaveNone) {
  Soup s;
  s.quad({-8, 0, -4}, {-1, 0, -4}, {-1, 0, 4}, {-8, 0, 4});  // a field, x -8..-1
  s.quad({1, 0, -4}, {8, 0, -4}, {8, 0, 4}, {1, 0, 4});      // another, x 1..8: a 2 m gap between
  s.box({3, 1, -1}, {5, 2.5f, 1});                            // a box standing over the second
  s.quad({-6, 5, 3}, {-6, 5, 3}, {-6, 9, 3}, {-6, 9, 3});     // degenerate: a line seen from above
  s.quad({-5, 0, -3}, {-5, 0, 3}, {-5, 7, 3}, {-5, 7, -3});   // a wall in the first field
  const GroundField f = cook::bake_ground(s.p, s.i);
  ASSERT_EQ(f.grid.columns, 65u);  // 16 m every 0.25 m
  ASSERT_EQ(f.grid.rows, 33u);
  auto at = [&](float x, float z) {
    return sample(f, uint32_t(std::lround((x - f.grid.origin[0]) / f.grid.cell_size)),
                  uint32_t(std::lround((z - f.grid.origin[1]) / f.grid.cell_size)));
  };
  EXPECT_FLOAT_EQ(at(4, 0), 2.5f) << "the box's top, above the field under it";
  EXPECT_FLOAT_EQ(at(3, 1), 2.5f) << "the box's corner: its top, not its bottom or its walls";
  EXPECT_FLOAT_EQ(at(6, 0), 0.0f);
  EXPECT_FLOAT_EQ(at(-5, 0), 0.0f) << "the wall is no ground";
  EXPECT_FLOAT_EQ(at(-1, 2), 0.0f) << "the first field's edge";
  EXPECT_EQ(at(0, 0), pack::kNoGround) << "the gap";
  EXPECT_EQ(at(-0.5f, -4), pack::kNoGround);
  EXPECT_FLOAT_EQ(at(1, -4), 0.0f) << "the second field's corner";
  EXPECT_FLOAT_EQ(f.grid.max_height, 2.5f);
  EXPECT_FLOAT_EQ(f.grid.min_height, 0.0f);
}

TEST(GroundBake, ALargeGroundHasAtMost512SamplesASide) {
  Soup s;
  s.quad({-1000, 3, -300}, {1000, 3, -300}, {1000, 3, 700}, {-1000, 3, 700});
  const GroundField f = cook::bake_ground(s.p, s.i);
  EXPECT_EQ(f.grid.columns, pack::kMaxGroundSamples);
  EXPECT_NEAR(f.grid.cell_size, 2000.0 / 511.0, 1e-3);
  EXPECT_EQ(f.grid.rows, 257u);  // 1000 m in 3.91 m cells, the last sample just past the edge
  EXPECT_GE(f.grid.origin[0] + f.grid.cell_size * float(f.grid.columns - 1), 999.9f) << "the far edge is covered";
  EXPECT_FLOAT_EQ(sample(f, 511, 0), 3.0f);
  EXPECT_EQ(sample(f, 0, 256), pack::kNoGround) << "the last row lies past the ground's far edge";
}

TEST(GroundBake, NoTriangleSeenFromAboveIsNoGround) {
  Soup s;
  s.quad({0, 0, 0}, {4, 0, 0}, {4, 3, 0}, {0, 3, 0});  // a wall alone
  EXPECT_EQ(cook::bake_ground(s.p, s.i).grid.columns, 0u);
  EXPECT_EQ(cook::bake_ground({}, {}).grid.columns, 0u);
}

namespace {

// A scene of a tilted plane ("Slope", x and z -10..10), a box ("Block") on it and a roof
// ("Roof") high above, with `ground` and `camera` as given (JSON text, may be empty).
fs::path write_ground_scene(const fs::path& dir, const std::string& ground, const std::string& camera) {
  fs::remove_all(dir);
  write_text(dir / "static.obj",
             "o Slope\nv -10 -1 -10\nv 10 4 -10\nv 10 4 10\nv -10 -1 10\nf 1 4 3\nf 1 3 2\n"
             "o Block\nv 2 0 2\nv 4 0 2\nv 4 6 2\nv 2 6 2\nv 2 0 4\nv 4 0 4\nv 4 6 4\nv 2 6 4\n"
             "f 5 6 7 8\nf 9 12 11 10\nf 5 9 10 6\nf 8 7 11 12\nf 5 8 12 9\nf 6 10 11 7\n"
             "o Roof\nv -8 20 -8\nv -4 20 -8\nv -4 20 -4\nv -8 20 -4\nf 13 16 15 14\n");
  std::string j = R"({"format": "meadow-scene", "version": 1, "groups": {"static": {"sources": ["static.obj"])";
  if (!ground.empty()) j += ", \"ground\": " + ground;
  j += "}}";
  if (!camera.empty()) j += ", \"camera\": " + camera;
  j += "}";
  write_text(dir / "scene.json", j);
  return dir / "scene.json";
}

std::map<std::string, bool> cooked_of(const CookResult& r) {
  std::map<std::string, bool> m;
  for (const auto& p : r.packs) m[p.file] = p.cooked;
  return m;
}

}  // namespace

TEST(GroundCook, TheStaticPackHoldsTheHeightfieldOfTheGroundObjectsAlone) {
  const fs::path d = test_dir();
  const fs::path scene = write_ground_scene(d / "src", R"(["Slope", "Block"])", "");
  CookResult r = cook_dir(scene, d / "out");
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  const pack::Pack p = open_pack(d / "out/static.mpk");
  const pack::GroundGrid* g = p.single<pack::GroundGrid>();
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(g->columns, 81u);
  ASSERT_EQ(g->rows, 81u);
  EXPECT_FLOAT_EQ(g->origin[0], -10.0f);
  const auto h = p.ground_heights();
  ASSERT_EQ(h.size(), 81u * 81u);
  auto at = [&](float x, float z) {
    return h[size_t(std::lround((z + 10) / g->cell_size)) * g->columns + size_t(std::lround((x + 10) / g->cell_size))];
  };
  EXPECT_NEAR(at(0, 0), 1.5f, 1e-5) << "the slope: y = 1.5 + x / 4";
  EXPECT_NEAR(at(-10, 7), -1.0f, 1e-5);
  EXPECT_NEAR(at(10, -10), 4.0f, 1e-5);
  EXPECT_FLOAT_EQ(at(3, 3), 6.0f) << "the block's top";
  EXPECT_NEAR(at(-6, -6), 0.0f, 1e-5) << "under the roof, which is not ground: the slope";
  EXPECT_FLOAT_EQ(g->max_height, 6.0f);
  // The geometry is all there still, the roof included.
  EXPECT_GE(p.table<pack::Batch>().size(), 1u);

  // No ground named: no heightfield, and the scene pack's camera has no box, clearance 1 m.
  const fs::path plain = write_ground_scene(d / "plain", "", "");
  ASSERT_EQ(cook_dir(plain, d / "plain_out").status, CookResult::Status::Ok);
  EXPECT_EQ(open_pack(d / "plain_out/static.mpk").single<pack::GroundGrid>(), nullptr);
  const pack::Pack sp = open_pack(d / "plain_out/scene.mpk");
  ASSERT_NE(sp.single<pack::CameraBounds>(), nullptr);
  EXPECT_EQ(sp.single<pack::CameraBounds>()->flags, 0u);
  EXPECT_FLOAT_EQ(sp.single<pack::CameraBounds>()->clearance, 1.0f);
}

TEST(GroundCook, TheScenePackHoldsTheCameraBoundsAndClearance) {
  const fs::path d = test_dir();
  const fs::path scene = write_ground_scene(
      d / "src", "", R"({"position": [0, 5, 0], "target": [1, 5, 0], "bounds": {"min": [-9, -2, -8], "max": [9, 30, 7.5]}, "clearance": 1.75})");
  CookResult r = cook_dir(scene, d / "out");
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  const pack::Pack p = open_pack(d / "out/scene.mpk");
  const pack::CameraBounds* c = p.single<pack::CameraBounds>();
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->flags, pack::kCameraBox);
  EXPECT_FLOAT_EQ(c->min[0], -9.0f);
  EXPECT_FLOAT_EQ(c->min[1], -2.0f);
  EXPECT_FLOAT_EQ(c->max[1], 30.0f);
  EXPECT_FLOAT_EQ(c->max[2], 7.5f);
  EXPECT_FLOAT_EQ(c->clearance, 1.75f);
}

TEST(GroundCook, TheGroundListKeysTheStaticPackAndTheCameraTheScenePack) {
  const fs::path d = test_dir();
  const std::string cam = R"({"bounds": {"min": [-9, -2, -8], "max": [9, 30, 8]}})";
  fs::path scene = write_ground_scene(d / "src", R"(["Slope"])", cam);
  ASSERT_EQ(cook_dir(scene, d / "out").status, CookResult::Status::Ok);
  const float before = open_pack(d / "out/static.mpk").single<pack::GroundGrid>()->max_height;
  EXPECT_FLOAT_EQ(before, 4.0f);

  // Another ground object: static.mpk again (and scene.mpk, which names it by hash).
  scene = write_ground_scene(d / "src", R"(["Slope", "Block"])", cam);
  CookResult r = cook_dir(scene, d / "out");
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  EXPECT_TRUE(cooked_of(r)["static.mpk"]);
  EXPECT_FLOAT_EQ(open_pack(d / "out/static.mpk").single<pack::GroundGrid>()->max_height, 6.0f);

  // Another ceiling: scene.mpk alone.
  scene = write_ground_scene(d / "src", R"(["Slope", "Block"])", R"({"bounds": {"min": [-9, -2, -8], "max": [9, 12, 8]}})");
  r = cook_dir(scene, d / "out");
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  EXPECT_FALSE(cooked_of(r)["static.mpk"]);
  EXPECT_TRUE(cooked_of(r)["scene.mpk"]);
  EXPECT_FLOAT_EQ(open_pack(d / "out/scene.mpk").single<pack::CameraBounds>()->max[1], 12.0f);

  // Another clearance: scene.mpk alone too.
  scene = write_ground_scene(d / "src", R"(["Slope", "Block"])",
                             R"({"bounds": {"min": [-9, -2, -8], "max": [9, 12, 8]}, "clearance": 3})");
  r = cook_dir(scene, d / "out");
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  EXPECT_FALSE(cooked_of(r)["static.mpk"]);
  EXPECT_TRUE(cooked_of(r)["scene.mpk"]);
  EXPECT_FLOAT_EQ(open_pack(d / "out/scene.mpk").single<pack::CameraBounds>()->clearance, 3.0f);
}

TEST(GroundCook, BadCameraAndGroundFieldsAreErrorsThatNameThePlace) {
  const fs::path d = test_dir();
  struct Bad {
    std::string ground, camera, message;
  };
  const Bad cases[] = {
      {R"(["Slope", "Meadow"])", "",
       "scene.json: error: at /groups/static/ground/1: no object named 'Meadow' in the static sources (static.obj)"},
      {R"("Slope")", "", "at /groups/static/ground: expected a list of object names"},
      {R"(["Slope", 3])", "", "at /groups/static/ground/1: expected an object name"},
      {"", R"({"bounds": {"min": [0, 5, 0], "max": [1, 3, 1]}})", "at /camera/bounds/min/1: min y 5.0 is greater than max y 3.0"},
      {"", R"({"bounds": {"min": [0, 0, 0], "max": [1e39, 3, 1]}})", "at /camera/bounds/max/0: value 1e+39 is outside"},
      {"", R"({"bounds": {"min": [0, 0, 0]}})", "at /camera/bounds: missing \"max\""},
      {"", R"({"bounds": [0, 0, 0]})", "at /camera/bounds: expected an object"},
      {"", R"({"clearance": -1})", "at /camera/clearance: value -1 is outside [0, 10000]"},
  };
  int n = 0;
  for (const Bad& b : cases) {
    const fs::path dir = d / std::to_string(n++);
    const fs::path scene = write_ground_scene(dir / "src", b.ground, b.camera);
    CookResult r = cook_dir(scene, dir / "out");
    EXPECT_EQ(r.status, CookResult::Status::BadInput) << b.message;
    EXPECT_NE(diags_text(r).find(b.message), std::string::npos) << "expected: " << b.message << "\ngot: " << diags_text(r);
    EXPECT_FALSE(fs::exists(dir / "out/static.mpk")) << "nothing is cooked: " << b.message;
  }
}
