// Smoke and fire, headless on llvmpipe with fixed time and seed: the small scene with a smoking
// chimney on its house and a fire at its campfire (scene.json's emitters), each frame against
// the same frame with --smoke off, so that what differs is the smoke or the fire alone.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "headless_util.h"

using namespace meadow::test;

namespace {

// The house's roof (the small scene's house box: x 8..14, z 0..6, 4 m high), and a fire on the
// ground downwind of it, out of the views across the wind through the chimney.
const glm::vec3 kChimney{11, 4, 3}, kFire{32, 0.5f, 20};

// The small scene with the emitters, cooked once per test process.
const fs::path& smoky_scene() {
  static const fs::path out = [] {
    const fs::path root = test_dir() / "smoky";
    fs::remove_all(root);
    const fs::path scene = write_small_scene(root / "src", 24, true);
    nlohmann::json j = nlohmann::json::parse(std::ifstream(scene));
    j["emitters"] = {{{"name", "Chimney"}, {"kind", "smoke"}, {"position", {kChimney.x, kChimney.y, kChimney.z}}},
                     {{"name", "Campfire"}, {"kind", "fire"}, {"position", {kFire.x, kFire.y, kFire.z}}}};
    std::ofstream(scene) << j.dump(1);
    auto r = cook_dir(scene, root / "packs");
    EXPECT_EQ(r.status, meadow::cook::CookResult::Status::Ok) << diags_text(r);
    return root / "packs";
  }();
  return out;
}

constexpr int kW = 240, kH = 160;
Image frame(const std::string& args, const std::string& name) {
  const fs::path png = test_dir() / name;
  fs::create_directories(test_dir());
  fs::remove(png);
  Ran r = view(smoky_scene().string() + " --headless --size 240x160 --seed 7 --time 20 " + args + " --screenshot " + png.string());
  EXPECT_EQ(r.rc, 0) << r.err;
  return load_png(png);
}

std::string camera(glm::vec3 eye, glm::vec3 target) {
  char s[160];
  std::snprintf(s, sizeof s, " --camera %g,%g,%g:%g,%g,%g ", eye.x, eye.y, eye.z, target.x, target.y, target.z);
  return s;
}

// Where and how much two frames differ: the difference's total (the largest channel's, over
// pixels that differ by more than 2) and its centroid (fractions of the image, y down), the
// parts above and below a row, and how much red and blue it adds in a box (fractions).
struct Difference {
  double total = 0, above = 0, below = 0, red = 0, blue = 0;
  glm::vec2 centroid{0.5f};
};
Difference difference(const Image& a, const Image& b, float row, glm::vec4 box = {0, 0, 1, 1}) {
  Difference d;
  if (!comparable(a, b)) return d;
  glm::dvec2 sum(0.0);
  for (int y = 0; y < a.h; ++y)
    for (int x = 0; x < a.w; ++x) {
      const glm::ivec3 c = a.at(x, y) - b.at(x, y);
      const int m = std::max({std::abs(c.r), std::abs(c.g), std::abs(c.b)});
      if (m <= 2) continue;
      d.total += m;
      sum += glm::dvec2((x + 0.5) / a.w, (y + 0.5) / a.h) * double(m);
      (float(y) / a.h < row ? d.above : d.below) += m;
      const glm::vec2 at((x + 0.5f) / a.w, (y + 0.5f) / a.h);
      if (at.x >= box.x && at.y >= box.y && at.x < box.z && at.y < box.w) {
        d.red += c.r;
        d.blue += c.b;
      }
    }
  if (d.total > 0) d.centroid = glm::vec2(sum / d.total);
  return d;
}

}  // namespace

// The wind blows towards (0.8, 0.6) over the ground. Seen from either side across it (the
// camera level with a point 3 m over the chimney, 20 m off), the smoke lies above the chimney
// and its mass leans downwind: to the right from one side, to the left from the other.
TEST(Smoke, RisesFromTheChimneyAndDriftsDownwind) {
  const glm::vec3 across(0.6f, 0.0f, -0.8f), above = kChimney + glm::vec3(0, 3, 0);
  // The chimney is on the middle column; 3 m below the middle at 20 m, with a 60 degree view:
  // 0.5 + 0.5 * (3 / 20) / tan(30 degrees) of the way down.
  const float chimney_row = 0.5f + 0.5f * (3.0f / 20.0f) / std::tan(glm::radians(30.0f));
  float lean[2];
  for (int side = 0; side < 2; ++side) {
    const glm::vec3 eye = above - across * (side == 0 ? 20.0f : -20.0f);
    const std::string cam = camera(eye, above), n = std::to_string(side);
    const Image on = frame(cam, "smoke_on_" + n + ".png"), off = frame(cam + "--smoke off", "smoke_off_" + n + ".png");
    ASSERT_TRUE(is_shot(on, kW, kH));
    ASSERT_TRUE(is_shot(off, kW, kH));
    const Difference d = difference(on, off, chimney_row);
    EXPECT_GT(d.total, 2000.0) << "side " << side << ": the smoke shows";
    EXPECT_GT(d.above, 8.0 * d.below) << "side " << side << ": it rises from the chimney";
    EXPECT_LT(d.centroid.y, chimney_row - 0.08f) << "side " << side << ": most of it is well above the chimney";
    lean[side] = d.centroid.x - 0.5f;
  }
  // From the first side the screen's right is downwind, from the second upwind.
  EXPECT_GT(lean[0], 0.04f) << "drifts downwind (to the right)";
  EXPECT_LT(lean[1], -0.04f) << "drifts downwind (to the left)";
}

// The fire's flames and sparks add warm light over its base (the middle of the frame; its smoke,
// higher up, greys the trees behind it).
TEST(Smoke, TheCampfireBurns) {
  const std::string cam = camera(kFire + glm::vec3(-5, 1.5f, 0), kFire + glm::vec3(0, 0.6f, 0));
  const Image on = frame(cam, "fire_on.png"), off = frame(cam + "--smoke off", "fire_off.png");
  ASSERT_TRUE(is_shot(on, kW, kH));
  ASSERT_TRUE(is_shot(off, kW, kH));
  const Difference d = difference(on, off, 0.5f, {0.4f, 0.4f, 0.6f, 0.65f});
  EXPECT_GT(d.total, 3000.0) << "the fire shows";
  EXPECT_GT(d.red, 2.0 * std::abs(d.blue)) << "warm: it adds red more than blue";
  EXPECT_NEAR(d.centroid.x, 0.5f, 0.1f) << "over the campfire";
}
