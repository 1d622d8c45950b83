// The viewer's effects, headless on llvmpipe with fixed time, step and seed: sun shadows, rain,
// day and night, fog, wind. Each compares real frames of the small scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "default_scene.h"
#include "headless_util.h"
#include "runtime/storm.h"


using namespace meadow::test;

namespace {

// One frame of the small scene (or `scene`): `args` after the scene, fixed time and seed,
// 240x160 (the caller asserts is_shot on it).
constexpr int kW = 240, kH = 160;
Image frame(const std::string& args, const std::string& name, const fs::path& scene = {}) {
  const fs::path png = test_dir() / name;
  fs::create_directories(test_dir());
  fs::remove(png);  // a picture left by an earlier run is not this one
  Ran r = view((scene.empty() ? cooked_scene() : scene).string() + " --headless --size 240x160 --seed 7 --time 2 " +
               args + " --screenshot " + png.string());
  EXPECT_EQ(r.rc, 0) << r.err;
  return load_png(png);
}

float luma(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// Pixels of a rectangle (fractions of the image) that differ by more than `by` in any channel.
// Of images that are not comparable: a test failure, and -1.
int differing(const Image& a, const Image& b, float x0, float y0, float x1, float y1, int by) {
  if (auto ok = comparable(a, b); !ok) {
    ADD_FAILURE() << ok.message();
    return -1;
  }
  int n = 0;
  for (int y = int(y0 * a.h); y < int(y1 * a.h); ++y)
    for (int x = int(x0 * a.w); x < int(x1 * a.w); ++x) {
      const glm::ivec3 d = glm::abs(a.at(x, y) - b.at(x, y));
      n += std::max({d.x, d.y, d.z}) > by;
    }
  return n;
}

}  // namespace

// The small scene's sun travels (-0.4, -0.8, -0.45): the house box (x 8..14, z 0..6, 4 m high)
// throws its shadow towards -x, -z. The camera looks straight down at the ground off its west
// wall, (7, 0, 2.5), in the house's shadow, at the middle of the frame; the ground north of
// the house, (7, 0, 8.5), near the top of the frame, is in the open sun.
const char* kBehindTheHouse = " --camera 7,14,2.51:7,0,2.5 ";

TEST(Effects, TheHouseShadowsTheGroundBehindItAndTheSunlitGroundKeepsItsValue) {
  const Image on = frame(kBehindTheHouse, "shadow_on.png"), off = frame(std::string(kBehindTheHouse) + "--shadow-size 0", "shadow_off.png");
  ASSERT_TRUE(is_shot(on, kW, kH));
  ASSERT_TRUE(is_shot(off, kW, kH));
  // The middle of the frame is the ground just beyond the house's corner, in its shadow.
  const float lit_off = luma(off.mean(0.47f, 0.47f, 0.53f, 0.53f)), lit_on = luma(on.mean(0.47f, 0.47f, 0.53f, 0.53f));
  EXPECT_LT(lit_on, lit_off * 0.8f) << "shadowed ground is darker with shadows on";
  const float open_off = luma(off.mean(0.47f, 0.1f, 0.53f, 0.16f)), open_on = luma(on.mean(0.47f, 0.1f, 0.53f, 0.16f));
  EXPECT_NEAR(open_on, open_off, 2.0f) << "sunlit ground keeps its value";
}

TEST(Effects, ATreesShadowHasHolesWhereItsLeavesDo) {
  // The first tree stands at (-30, 0, 20): an oak whose crown is a sphere of leaf cards cut out
  // by the leaf texture. Its shadow falls towards -x, -z, seen here from that side.
  const std::string cam = " --camera -38,5,11:-31.5,0,18 ";
  const Image on = frame(cam, "tree_shadow_on.png"), off = frame(cam + "--shadow-size 0", "tree_shadow_off.png");
  ASSERT_TRUE(is_shot(on, kW, kH));
  ASSERT_TRUE(is_shot(off, kW, kH));
  int dark = 0, lit = 0, total = 0;
  for (int y = int(0.35f * on.h); y < int(0.85f * on.h); ++y)
    for (int x = int(0.25f * on.w); x < int(0.75f * on.w); ++x) {
      const float a = luma(glm::vec3(on.at(x, y))), b = luma(glm::vec3(off.at(x, y)));
      ++total;
      dark += a < b * 0.75f;
      lit += a > b * 0.93f;
    }
  EXPECT_GT(dark, total / 20) << "the crown casts a shadow";
  EXPECT_GT(lit, total / 20) << "light comes through the gaps between the leaves: not a solid blob";
}

TEST(Effects, MovingTheCameraByLessThanAShadowTexelLeavesTheShadowUnchanged) {
  const Image a = frame(" --camera 4,9,-9:7,0,-1 ", "still_a.png"),
              b = frame(" --camera 4.0004,9,-9.0003:7.0004,0,-0.9997 ", "still_b.png");
  ASSERT_TRUE(is_shot(a, kW, kH));
  ASSERT_TRUE(is_shot(b, kW, kH));
  // The camera moved 0.5 mm: the picture hardly shifts, and the shadow must not crawl.
  EXPECT_LT(mean_abs_diff(a, b), 0.25);
  EXPECT_LT(differing(a, b, 0, 0, 1, 1, 12), a.w * a.h / 500);
}

TEST(Effects, MShowsTheCascadesDepthMaps) {
  const Image plain = frame(kCamera, "m_off.png"), shown = frame(std::string(kCamera) + "--frames 2 --press M", "m_on.png");
  ASSERT_TRUE(is_shot(plain, kW, kH));
  ASSERT_TRUE(is_shot(shown, kW, kH));
  // A tile a cascade along the bottom of the frame: grey depths, unlike the green ground there.
  const glm::vec3 tile = shown.mean(0.05f, 0.8f, 0.3f, 0.95f), ground = plain.mean(0.05f, 0.8f, 0.3f, 0.95f);
  EXPECT_LT(std::abs(tile.r - tile.g), 8.0f) << "grey";
  EXPECT_GT(ground.g - ground.r, 20.0f) << "green without M";
}

// Pixels that differ between a and b by more than `by` but are alike (within 2) in c and d.
int differing_only(const Image& a, const Image& b, const Image& c, const Image& d, float x0, float y0, float x1, float y1,
                   int by) {
  for (const Image* other : {&b, &c, &d})
    if (auto ok = comparable(a, *other); !ok) {
      ADD_FAILURE() << ok.message();
      return -1;
    }
  int n = 0;
  for (int y = int(y0 * a.h); y < int(y1 * a.h); ++y)
    for (int x = int(x0 * a.w); x < int(x1 * a.w); ++x) {
      const glm::ivec3 ab = glm::abs(a.at(x, y) - b.at(x, y)), cd = glm::abs(c.at(x, y) - d.at(x, y));
      n += std::max({ab.x, ab.y, ab.z}) > by && std::max({cd.x, cd.y, cd.z}) <= 2;
    }
  return n;
}

TEST(Effects, RainAddsStreaks) {
  // Rain also greys the sky and dims the sun, so streaks are found as what moves: the same rain
  // a moment apart, where the same moments without rain are alike (the balloon and the trees
  // move too).
  const std::string cam = " --camera 30,4,-30:0,6,0 --fixed-dt 0.1 --frames 20 ";
  const Image a = frame(cam + "--press P", "rain_a.png"), b = frame(cam + "--press P --time 2.27", "rain_b.png");
  const Image dry_a = frame(cam, "dry_a.png"), dry_b = frame(cam + "--time 2.27", "dry_b.png");
  for (const Image* img : {&a, &b, &dry_a, &dry_b}) ASSERT_TRUE(is_shot(*img, kW, kH));
  // Over the dark ground in front (over the pale sky they are fainter, as real rain is).
  const int streaks = differing_only(a, b, dry_a, dry_b, 0, 0.65f, 1, 1, 8);
  EXPECT_GT(streaks, 60) << "rain streaks";
  EXPECT_LT(streaks, a.w * a.h * 35 / 100 / 4) << "streaks, not a veil";
}

// Pixels of the middle of the frames that change from each frame to the next, from frame
// `from` on (what moves: rain, flakes).
int moved(const std::vector<Image>& shots, size_t from) {
  int n = 0;
  for (size_t i = std::max<size_t>(from, 1); i < shots.size(); ++i) n += differing(shots[i], shots[i - 1], 0.2f, 0.2f, 0.8f, 0.8f, 2);
  return n;
}

// Frames of the small scene (or `scene`) after `args`, written to `dir` (--capture); the caller
// asserts is_shot on each.
std::vector<Image> frames(const std::string& args, const fs::path& dir, int count, const fs::path& scene = {}) {
  fs::remove_all(dir);
  Ran r = view((scene.empty() ? cooked_scene() : scene).string() + " --headless --size 240x160 --seed 7 --time 2 " +
               args + " --capture " + dir.string());
  EXPECT_EQ(r.rc, 0) << r.err;
  std::vector<Image> out;
  for (int i = 0; i < count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    out.push_back(load_png(dir / name));
  }
  return out;
}

TEST(Effects, NoRainFallsUnderARoof) {
  // Under the shelter (a roof on no walls over x -22..-18, z -20..-16, 3 m up), looking down at
  // the ground below the roof, in full rain (after 5 s of it), frame after frame: nothing there
  // moves, no drops and no splashes. In the open, the same view shows both.
  const std::string rain = " --fixed-dt 0.2 --frames 36 --press P ";
  const auto under = frames(" --camera -20,2.4,-18:-20,0,-17.99 " + rain, test_dir() / "under", 36);
  const auto open = frames(" --camera -28,2.4,-26:-28,0,-25.99 " + rain, test_dir() / "open", 36);
  ASSERT_EQ(under.size(), 36u);
  ASSERT_EQ(open.size(), 36u);
  for (const auto* shots : {&under, &open})
    for (const Image& img : *shots) ASSERT_TRUE(is_shot(img, kW, kH));
  EXPECT_EQ(moved(under, 26), 0) << "rain under the roof";
  EXPECT_GT(moved(open, 26), 30) << "rain in the open";
  // The ground stays dry under the roof: in the roof's shadow (ambient light only, which rain
  // hardly changes) it keeps its brightness, where wet ground in the open turns darker.
  const Image dry = frame(" --camera -20,2.4,-18:-20,0,-17.99 ", "under_dry.png");
  const Image open_dry = frame(" --camera -28,2.4,-26:-28,0,-25.99 ", "open_dry.png");
  ASSERT_TRUE(is_shot(dry, kW, kH));
  ASSERT_TRUE(is_shot(open_dry, kW, kH));
  const float under_ratio = luma(under.back().mean(0.6f, 0.65f, 0.9f, 0.95f)) / luma(dry.mean(0.6f, 0.65f, 0.9f, 0.95f));
  const float open_ratio = luma(open.back().mean(0.6f, 0.55f, 0.95f, 0.95f)) / luma(open_dry.mean(0.6f, 0.55f, 0.95f, 0.95f));
  EXPECT_GT(under_ratio, 0.85f) << "dry under the roof";
  EXPECT_LT(open_ratio, 0.75f) << "wet in the open";
}

TEST(Effects, NightFallsSteadilyAndTheSkyMidwayIsABlend) {
  const fs::path dir = test_dir() / "dusk";
  fs::remove_all(dir);
  Ran r = view(cooked_scene().string() + " --headless --size 160x90 --seed 7 " + kCamera +
               "--press N --fixed-dt 0.5 --frames 13 --capture " + dir.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  std::vector<float> mean;
  std::vector<glm::vec3> sky;
  for (int i = 0; i < 13; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    const Image img = load_png(dir / name);
    ASSERT_TRUE(is_shot(img, 160, 90)) << name;
    mean.push_back(luma(img.mean(0, 0, 1, 1)));
    sky.push_back(img.mean(0, 0, 1, 0.12f));
  }
  for (size_t i = 1; i < mean.size(); ++i) EXPECT_LE(mean[i], mean[i - 1] + 0.5f) << "frame " << i;
  EXPECT_LT(mean.back(), mean.front() * 0.5f);
  // No jump: no step between frames takes more than a third of the whole fall.
  for (size_t i = 1; i < mean.size(); ++i) EXPECT_LT(mean[i - 1] - mean[i], (mean.front() - mean.back()) / 3) << i;
  // Midway (2.5 s of 5) the sky lies between day's and night's, channel by channel.
  const glm::vec3 mid = sky[5], day = sky[0], night = sky.back();
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(mid[c], std::max(day[c], night[c]) - 2.0f) << "channel " << c;
    EXPECT_GT(mid[c], std::min(day[c], night[c]) + 2.0f) << "channel " << c;
  }
}

TEST(Effects, AtNightTheLampsLightTheGroundAndLTurnsThemOff) {
  // Looking down at the ground below the left street lamp (6, 4, 8). The small scene's lamps are
  // dim (intensity 5 against a moon of 0.4; the default scene's are 25 to 36), so this asks for
  // a clear step, not the dark of the default valley.
  const std::string cam = " --camera 6,9,15:6,0,8 --fixed-dt 2 --frames 4 ";
  const Image lit = frame(cam + "--press N", "night_lamps.png"), dark = frame(cam + "--press \"N L\"", "night_no_lamps.png");
  ASSERT_TRUE(is_shot(lit, kW, kH));
  ASSERT_TRUE(is_shot(dark, kW, kH));
  EXPECT_LT(luma(dark.mean(0.4f, 0.4f, 0.6f, 0.6f)), luma(lit.mean(0.4f, 0.4f, 0.6f, 0.6f)) * 0.85f);
}

TEST(Effects, FogIsDenserLowDown) {
  // The same ground 30 m away, from low over it and from high above: the low ray runs through
  // the valley's fog, the high one mostly above it. The fog colour is the scene default's.
  const glm::vec3 fog_color = glm::vec3(0.68f, 0.72f, 0.76f);
  const std::string fog = " --frames 4 --press \"F 7 7 7 7\" ";
  const Image low = frame(" --camera -30,1,0.5:0,0,0.5 " + fog, "fog_low.png"),
              high = frame(" --camera 0.5,30,0.4:0.5,0,0.5 " + fog, "fog_high.png");
  ASSERT_TRUE(is_shot(low, kW, kH));
  ASSERT_TRUE(is_shot(high, kW, kH));
  // Where the fog colour lands in the picture: tone curve and sRGB aside, compare distances.
  auto towards = [&](const Image& img) {
    const glm::vec3 c = img.mean(0.45f, 0.45f, 0.55f, 0.55f) / 255.0f;
    return glm::length(c - glm::pow(fog_color, glm::vec3(1.0f / 2.2f)));
  };
  EXPECT_LT(towards(low), towards(high) * 0.8f);
}

TEST(Effects, WindMovesTheTreesAndNotTheGround) {
  // The line of trees across the valley, and the open ground in front of them.
  const std::string cam = " --camera -6,3,22:-12,2,10 --shadow-size 0 ";
  const Image a = frame(cam + "--time 1", "wind_a.png"), b = frame(cam + "--time 2.3", "wind_b.png");
  ASSERT_TRUE(is_shot(a, kW, kH));
  ASSERT_TRUE(is_shot(b, kW, kH));
  EXPECT_GT(differing(a, b, 0, 0.1f, 1, 0.6f, 8), 100) << "the trees sway";
  EXPECT_EQ(differing(a, b, 0, 0.85f, 1, 1, 0), 0) << "the ground stays";
}

// The reflection pass, on a scene made here: a pond (a level, glossy quad) on a meadow and a
// red tower standing beyond it. Any artist's scene gets its mirror this way, not only the
// default scene's lake.
namespace {
const fs::path& pond_scene() {
  static const fs::path packs = [] {
    const fs::path d = test_dir() / "pond";
    fs::remove_all(d);
    write_text(d / "src/pond.mtl",
               "newmtl Meadow\nKd 0.25 0.45 0.2\nNs 20\nKs 0.2 0.2 0.2\n"
               "newmtl Water\nKd 0.05 0.12 0.2\nNs 810\nKs 0.8 0.8 0.8\n"
               "newmtl Tower\nKd 0.8 0.08 0.05\nNs 30\nKs 0.3 0.3 0.3\n");
    // The meadow, 80 m square; the pond 12 m square at 0.1 m, its far edge at z -8; the tower
    // 4 m wide and 8 m high, from z -12 to -10.
    std::string obj = "mtllib pond.mtl\n";
    obj += "v -40 0 -40\nv 40 0 -40\nv 40 0 40\nv -40 0 40\n";
    obj += "v -6 0.1 -8\nv 6 0.1 -8\nv 6 0.1 4\nv -6 0.1 4\n";
    const float x0 = -2, x1 = 2, y1 = 8, z0 = -12, z1 = -10;
    for (float z : {z0, z1})
      for (float y : {0.0f, y1})
        for (float x : {x0, x1}) obj += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
    obj += "vn 0 1 0\nusemtl Meadow\nf 1//1 4//1 3//1\nf 1//1 3//1 2//1\n";
    obj += "usemtl Water\nf 5//1 8//1 7//1\nf 5//1 7//1 6//1\n";
    // The tower's corners: 9 + (x) + 2 (y) + 4 (z); each face wound outwards.
    obj += "usemtl Tower\n";
    const int q[6][4] = {{13, 14, 16, 15}, {10, 9, 11, 12}, {9, 13, 15, 11}, {14, 10, 12, 16}, {11, 15, 16, 12}, {9, 10, 14, 13}};
    for (const auto& f : q)
      obj += "f " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\nf " +
             std::to_string(f[0]) + " " + std::to_string(f[2]) + " " + std::to_string(f[3]) + "\n";
    write_text(d / "src/pond.obj", obj);
    auto c = cook_dir(d / "src/pond.obj", d / "packs");
    EXPECT_EQ(c.status, meadow::cook::CookResult::Status::Ok) << diags_text(c);
    return d / "packs";
  }();
  return packs;
}

// The pond from its near side, looking across it at the tower; with `args` after.
Image pond_frame(const std::string& args, const std::string& name, const fs::path& stats = {}) {
  const fs::path png = test_dir() / name;
  fs::remove(png);
  Ran r = view(pond_scene().string() + " --headless --size 240x160 --time 2 --camera 0,2.5,14:0,1,-8 " + args +
               (stats.empty() ? "" : " --stats " + stats.string()) + " --screenshot " + png.string());
  EXPECT_EQ(r.rc, 0) << r.err;
  return load_png(png);
}

float redness(glm::vec3 c) { return c.r - 0.5f * (c.g + c.b); }
}  // namespace

TEST(Effects, ThePondMirrorsTheTowerBeyondIt) {
  const Image on = pond_frame("", "pond_on.png"), off = pond_frame("--reflections off", "pond_off.png");
  ASSERT_TRUE(is_shot(on, kW, kH));
  ASSERT_TRUE(is_shot(off, kW, kH));
  // The tower stands over the middle of the frame; the pond lies from about 0.54 to 0.64 of its
  // height. Under the tower, in the water, its mirror image is red; beside it the water
  // mirrors the sky.
  const float under_on = redness(on.mean(0.47f, 0.56f, 0.53f, 0.62f)), under_off = redness(off.mean(0.47f, 0.56f, 0.53f, 0.62f));
  EXPECT_GT(under_on, under_off + 8.0f) << "the water under the tower turns red with its reflection";
  const float beside_on = redness(on.mean(0.2f, 0.56f, 0.3f, 0.62f));
  EXPECT_LT(beside_on, under_on - 8.0f) << "the water beside it does not";
  // What stands above the water is as it was.
  EXPECT_LE(differing(on, off, 0.0f, 0.0f, 1.0f, 0.5f, 2), int(0.01f * kW * kH / 2));
}

TEST(Effects, TheReflectionPassRunsOnlyWhileAMirrorIsInView) {
  const fs::path towards = test_dir() / "pond_towards.json", away = test_dir() / "pond_away.json";
  ASSERT_TRUE(is_shot(pond_frame("", "pond_towards.png", towards), kW, kH));
  ASSERT_TRUE(is_shot(pond_frame("--camera 0,2.5,14:0,1,40", "pond_away.png", away), kW, kH));
  auto passes = [](const fs::path& p) {
    std::ifstream f(p);
    return nlohmann::json::parse(f)["gpu_ms"];
  };
  EXPECT_TRUE(passes(towards).contains("reflection"));
  EXPECT_FALSE(passes(away).contains("reflection"));
}

// Snow (K), on the default scene: its house's red roof, an open meadow, and the barn's floor
// under its roof (the barn at (-16, -12), its doors open to +x), each seen from straight above.
namespace {
const char* kOnTheHouse = " --camera 8,16,0.5:8,0,0.51 ";
const char* kOnTheMeadow = " --camera 20,2.4,20:20,0,20.01 ";
const char* kInTheBarn = " --camera -16,1.6,-12:-16,0,-11.99 ";

}  // namespace

TEST(Effects, SnowWhitensTheRoofAndTheOpenMeadowOverTimeAndNotTheFloorUnderTheBarnsRoof) {
  // 5 s, then 25 s of snow, against none over the same 25 s (the same frames without K).
  auto after = [](const char* cam, const std::string& snow, float dt, const std::string& name) {
    return frame(std::string(cam) + snow + " --fixed-dt " + std::to_string(dt) + " --frames 5", name, default_scene());
  };
  for (const char* cam : {kOnTheHouse, kOnTheMeadow, kInTheBarn}) {
    const Image bare = after(cam, "", 5.0f, "snow_bare.png"), early = after(cam, "--press K", 1.0f, "snow_early.png"),
                white = after(cam, "--press K", 5.0f, "snow_white.png");
    for (const Image* img : {&bare, &early, &white}) ASSERT_TRUE(is_shot(*img, kW, kH));
    const glm::vec3 b = bare.mean(0.35f, 0.35f, 0.65f, 0.65f), e = early.mean(0.35f, 0.35f, 0.65f, 0.65f),
                    w = white.mean(0.35f, 0.35f, 0.65f, 0.65f);
    if (cam == kInTheBarn) {
      EXPECT_NEAR(luma(w) / luma(b), 1.0f, 0.15f) << "no snow on the barn's floor";
      continue;
    }
    EXPECT_GT(luma(w), 150.0f) << cam << ": white after 25 s of snow";
    EXPECT_GT(luma(w), luma(b) * 1.5f) << cam;
    EXPECT_GT(luma(w), luma(e) + 10.0f) << cam << ": whiter after 25 s than after 5";
    EXPECT_LT(std::abs(w.r - w.b), 25.0f) << cam << ": white, not the roof's red or the grass's green";
  }
}

TEST(Effects, NoSnowFallsInTheBarn) {
  // As NoRainFallsUnderARoof: on the barn's floor nothing moves, frame after frame; on the
  // open meadow the flakes do.
  const std::string snow = " --fixed-dt 0.2 --frames 12 --press K ";
  const auto barn = frames(std::string(kInTheBarn) + snow, test_dir() / "snow_barn", 12, default_scene());
  const auto open = frames(std::string(kOnTheMeadow) + snow, test_dir() / "snow_open", 12, default_scene());
  for (const auto* shots : {&barn, &open})
    for (const Image& img : *shots) ASSERT_TRUE(is_shot(img, kW, kH));
  EXPECT_EQ(moved(barn, 6), 0) << "flakes in the barn";
  EXPECT_GT(moved(open, 6), 30) << "flakes over the meadow";
}

TEST(Effects, MeltedSnowGivesTheRoofItsColourBack) {
  // 9.9 s of snow (K, then K again), then 40 s more: it has melted (a minute for a full cover);
  // the roof is as it is after the same 50 s without snow.
  const std::string steps = " --fixed-dt 9.9 --frames 5 ";
  const Image melted = frame(std::string(kOnTheHouse) + steps + "--press \"K K\"", "melted.png", default_scene());
  const Image never = frame(std::string(kOnTheHouse) + steps, "never_snowed.png", default_scene());
  const Image snowing = frame(std::string(kOnTheHouse) + steps + "--press K", "still_snowing.png", default_scene());
  for (const Image* img : {&melted, &never, &snowing}) ASSERT_TRUE(is_shot(*img, kW, kH));
  EXPECT_EQ(differing(melted, never, 0.0f, 0.0f, 1.0f, 1.0f, 2), 0) << "the roof's colour back";
  EXPECT_GT(differing(snowing, never, 0.35f, 0.35f, 0.65f, 0.65f, 20), int(0.09f * kW * kH * 0.5f)) << "while it snows it is white";
}

// A thunderstorm (T) over the small scene: the frame at the first strike (runtime/storm.h
// says when, for the seed) is brighter than the frames before and after it; the same seed
// strikes the same; thunder is logged distance / 343 m/s after its flash.
TEST(Effects, LightningFlashesAtItsStrikeTheSameForASeedAndThunderFollowsAtTheSpeedOfSound) {
  constexpr float dt = 0.1f;
  const meadow::view::Strike first = meadow::view::strike(7, 0);
  // Frame k shows the storm's clock at (k + 1) dt (the weather moves on before the frame is drawn).
  const int k = int(std::ceil(first.time / dt - 1e-4f)) - 1;
  // On until the first strike's thunder has come.
  const int count = k + 6 + int(std::ceil(first.distance / 343.0f / dt));
  auto run = [&](uint32_t seed, const std::string& name) {
    const fs::path stats = test_dir() / (name + ".json");
    Ran r = view(cooked_scene().string() + " --headless --size 240x160 --time 2 --seed " + std::to_string(seed) +
                 " --camera 30,6,-30:0,1,0 --press T --fixed-dt 0.1 --frames " + std::to_string(count) + " --stats " +
                 stats.string() + " --capture " + (test_dir() / name).string());
    EXPECT_EQ(r.rc, 0) << r.err;
    std::ifstream f(stats);
    return nlohmann::json::parse(f);
  };
  auto shot = [&](const std::string& name, int i) {
    char file[32];
    std::snprintf(file, sizeof file, "frame_%05d.png", i);
    return load_png(test_dir() / name / file);
  };
  const nlohmann::json stats = run(7, "storm");
  const Image before = shot("storm", k - 3), flash = shot("storm", k), after = shot("storm", k + 4);
  for (const Image* img : {&before, &flash, &after}) ASSERT_TRUE(is_shot(*img, kW, kH));
  // The ground in the lower part of the frame (the sky above it is bright already).
  const float b = luma(before.mean(0, 0.6f, 1, 1)), f = luma(flash.mean(0, 0.6f, 1, 1)), a = luma(after.mean(0, 0.6f, 1, 1));
  EXPECT_GT(f, b * 1.5f) << "the flash frame is brighter than the one before";
  EXPECT_GT(f, a * 1.5f) << "and than the one after";
  EXPECT_NEAR(a, b, b * 0.1f) << "the light returns";
  // Logged: the flash when it struck, and (here, within the frames) its thunder.
  ASSERT_TRUE(stats.contains("storm")) << stats.dump();
  ASSERT_EQ(stats["storm"]["flashes"].size(), 1u);
  EXPECT_NEAR(stats["storm"]["flashes"][0]["time"].get<double>(), 2.0 + first.time, 1e-3);
  EXPECT_NEAR(stats["storm"]["flashes"][0]["distance"].get<double>(), first.distance, 1e-2);
  ASSERT_GE(stats["storm"]["thunder"].size(), 1u) << stats["storm"].dump();
  const auto& clap = stats["storm"]["thunder"][0];
  EXPECT_EQ(clap["flash"], 0);
  EXPECT_NEAR(clap["delay"].get<double>(), first.distance / 343.0, 1e-3);
  EXPECT_NEAR(clap["time"].get<double>(), 2.0 + first.time + first.distance / 343.0, 1e-3);
  // The same seed again: the same flash frame, to the pixel; another seed strikes elsewhere, at another time.
  run(7, "storm_again");
  EXPECT_EQ(differing(shot("storm_again", k), flash, 0, 0, 1, 1, 0), 0) << "the same bolt";
  const nlohmann::json other = run(8, "storm_other");
  ASSERT_TRUE(other.contains("storm")) << "seed 8 strikes within the run too";
  EXPECT_NE(other["storm"]["flashes"][0]["time"].get<double>(), stats["storm"]["flashes"][0]["time"].get<double>());
}

TEST(Effects, ThunderFollowsEachFlashByItsDistanceOverTheSpeedOfSound) {
  // A longer storm, every flash and clap in --stats (headless: silent).
  const fs::path stats = test_dir() / "long_storm.json";
  Ran r = view(cooked_scene().string() + " --headless --size 64x36 --seed 3 --press T --fixed-dt 0.5 --frames 80 --stats " +
               stats.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream f(stats);
  const nlohmann::json j = nlohmann::json::parse(f);
  const auto& flashes = j["storm"]["flashes"];
  const auto& thunder = j["storm"]["thunder"];
  ASSERT_GE(flashes.size(), 3u);
  ASSERT_GE(thunder.size(), 2u);
  for (const auto& clap : thunder) {
    const auto& flash = flashes[clap["flash"].get<size_t>()];
    EXPECT_NEAR(clap["time"].get<double>() - flash["time"].get<double>(), flash["distance"].get<double>() / 343.0, 1e-3);
    EXPECT_EQ(clap["distance"], flash["distance"]);
  }
  for (size_t i = 1; i < flashes.size(); ++i) {
    const double gap = flashes[i]["time"].get<double>() - flashes[i - 1]["time"].get<double>();
    EXPECT_GE(gap, 3.0 - 1e-3);
    EXPECT_LE(gap, 12.0 + 1e-3);
  }
}

TEST(Effects, NoSnowSettlesOnTheLakeWhetherOrNotItIsMirrored) {
  // Straight down at the lake's middle (-2, 17) after 25 s of snow, with and without the
  // reflection pass: water, not snow.
  for (const char* mirror : {"on", "off"}) {
    const Image img = frame(std::string(" --camera -2,10,17:-2,0,17.01 --press K --fixed-dt 5 --frames 5 --reflections ") + mirror,
                            std::string("lake_in_snow_") + mirror + ".png", default_scene());
    ASSERT_TRUE(is_shot(img, kW, kH));
    const glm::vec3 c = img.mean(0.4f, 0.4f, 0.6f, 0.6f);
    EXPECT_GT(c.b, c.r + 20.0f) << "reflections " << mirror << ": the lake stays blue";
  }
}

// Lamp shadows, on the default scene at night (N's change over: 12 frames of half a second),
// each place seen from straight above with the lamps' shadows and without.
TEST(Effects, AtNightTheBarnsWallsKeepItsLanternInAndTheHouseShadowsTheStreetLamps) {
  const std::string night = " --press N --fixed-dt 0.5 --frames 12 ";
  auto both = [&](const char* cam, const std::string& name) {
    std::pair<Image, Image> p{frame(std::string(cam) + night, name + "_on.png", default_scene()),
                              frame(std::string(cam) + night + "--lamp-shadows off", name + "_off.png", default_scene())};
    EXPECT_TRUE(is_shot(p.first, kW, kH));
    EXPECT_TRUE(is_shot(p.second, kW, kH));
    return p;
  };
  auto centre = [](const Image& img) { return luma(img.mean(0.25f, 0.25f, 0.75f, 0.75f)); };
  // The meadow outside the barn's south wall, 5 to 9 m from the lantern that hangs inside.
  const auto [outside_on, outside_off] = both(" --camera -16,4,-4.5:-16,0,-4.49 ", "lamps_outside_barn");
  EXPECT_LT(centre(outside_on), 0.8f * centre(outside_off)) << "the lantern no longer lights the meadow through the walls";
  // Inside, the floor it lights is as lit as without shadows: nothing shadows itself.
  const auto [inside_on, inside_off] = both(kInTheBarn, "lamps_in_barn");
  EXPECT_NEAR(centre(inside_on) / centre(inside_off), 1.0f, 0.05f);
  // North of the house, where the house stands between the ground and the southern street lamp
  // (the northern one still reaches it along the house's north wall): the house's shadow covers
  // a part of the picture. The lamps' range ends a few metres past the house, so what the
  // shadow takes is their faint outer light.
  const auto [behind_on, behind_off] = both(" --camera 10,3,-4.2:10,0,-4.19 ", "lamps_behind_house");
  EXPECT_LT(luma(behind_on.mean(0, 0, 1, 1)), luma(behind_off.mean(0, 0, 1, 1)) - 0.5f);
  EXPECT_GT(differing(behind_on, behind_off, 0, 0, 1, 1, 2), kW * kH / 8) << "the house's shadow from the street lamp";
}
