// The real viewer, headless on Mesa's llvmpipe, on scenes the tests cook themselves.
#include <gtest/gtest.h>
#include <stb_image.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>

#include <set>
#include <tuple>
#include <sstream>

#include "headless_util.h"

using namespace meadow;
using namespace meadow::test;

TEST(HeadlessView, RendersTheSceneWithSkyTerrainAndTreesWhereTheCameraExpectsThem) {
  const fs::path shot = test_dir() / "shot.png", stats = test_dir() / "stats.json";
  fs::create_directories(test_dir());
  fs::remove(shot);
  fs::remove(stats);
  Ran r = view(cooked_scene().string() + " --headless --frames 3" + kSize + kCamera + "--screenshot " + shot.string() +
               " --stats " + stats.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  Image img = load_png(shot);
  ASSERT_TRUE(is_shot(img, 320, 180));
  // Sky: the top rows are light and blue-ish.
  const glm::vec3 sky = img.mean(0.0f, 0.0f, 1.0f, 0.12f);
  EXPECT_GT(sky.b, sky.r) << "sky " << sky.r << "," << sky.g << "," << sky.b;
  EXPECT_GT(sky.b, 150.0f);
  // Terrain: the bottom rows are grass, green above red and blue.
  const glm::vec3 ground = img.mean(0.55f, 0.85f, 1.0f, 1.0f);
  EXPECT_GT(ground.g, ground.r) << "ground " << ground.r << "," << ground.g << "," << ground.b;
  EXPECT_GT(ground.g, ground.b);
  // Not blank: the picture has structure.
  double var = 0;
  const glm::vec3 m = img.mean(0, 0, 1, 1);
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x) var += glm::length(glm::vec3(img.at(x, y)) - m);
  EXPECT_GT(var / (img.w * img.h), 15.0);

  std::ifstream f(stats);
  auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["frames"], 3);
  // Headless draws nothing while packs stream in: every frame drawn is a counted one.
  EXPECT_EQ(j["frames_drawn"], 3);
  EXPECT_NE(j["renderer"].get<std::string>().find("llvmpipe"), std::string::npos);
  EXPECT_GT(j["triangles"]["last"].get<int>(), 100);
  EXPECT_GT(j["instances_drawn"].get<int>(), 0) << "trees should be in view";
  EXPECT_GT(j["time_to_first_frame_ms"].get<double>(), 0.0);
  EXPECT_GE(j["time_to_fully_loaded_ms"].get<double>(), j["time_to_first_frame_ms"].get<double>());
  // The shading budget (under twice the pixels): with the depth prepass each pixel is shaded
  // once, by geometry or by the sky, and nothing hidden is shaded at all.
  const double shaded = j["fragments"]["shaded"]["per_pixel"].get<double>();
  EXPECT_GT(shaded, 0.95);
  EXPECT_LT(shaded, 1.2);
  // The pipeline statistic counts at least what was shaded (llvmpipe counts every rasterized
  // fragment, prepass included).
  EXPECT_GE(j["fragments"]["invocations"]["last"].get<uint64_t>(), j["fragments"]["shaded"]["last"].get<uint64_t>());
  EXPECT_GT(j["fragments"]["invocations"]["prepass"].get<uint64_t>(), 0u);
  EXPECT_GT(j["bytes_uploaded"].get<int>(), 10000);
}

TEST(HeadlessView, TreesAreDrawnWhereTheyStand) {
  // The first tree (an oak) stands at (-30, 0, 20); look at its crown from 12 m.
  const fs::path shot = test_dir() / "tree.png";
  fs::create_directories(test_dir());
  fs::remove(shot);
  Ran r = view(cooked_scene().string() + " --headless" + kSize + "--camera -30,4,32:-30,4,20 --screenshot " + shot.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  Image img = load_png(shot);
  ASSERT_TRUE(is_shot(img, 320, 180));
  int leafy = 0, n = 0;
  for (int y = int(img.h * 0.25); y < int(img.h * 0.6); ++y)
    for (int x = int(img.w * 0.4); x < int(img.w * 0.6); ++x, ++n) {
      const glm::ivec3 c = img.at(x, y);
      leafy += c.g > c.r + 20 && c.g > c.b + 20;
    }
  EXPECT_GT(leafy, n / 3) << "the crown is green and fills the middle of the view";
}

// --wind scales the scene's wind: at 0 the trees stand at rest, so two moments look the same
// (as in Blender's still render); with the scene's own wind the crowns move between them.
TEST(HeadlessView, WindZeroHoldsTheTreesStillAndTheScenesWindMovesThem) {
  fs::create_directories(test_dir());
  auto tree_at = [](const std::string& time, const std::string& wind) {
    const fs::path shot = test_dir() / ("wind_" + wind + "_t" + time + ".png");
    fs::remove(shot);
    Ran r = view(cooked_scene().string() + " --headless" + kSize + "--camera -30,4,26:-30,4,20 --time " + time +
                 (wind.empty() ? "" : " --wind " + wind) + " --screenshot " + shot.string());
    EXPECT_EQ(r.rc, 0) << r.err;
    return load_png(shot);
  };
  // The oak's crown fills the middle of the view (the balloon's shadow crosses the ground
  // beside it as the balloon flies on, wind or none).
  auto crown_diff = [](const Image& a, const Image& b) {
    double sum = 0;
    int n = 0;
    for (int y = int(a.h * 0.35); y < int(a.h * 0.85); ++y)
      for (int x = int(a.w * 0.36); x < int(a.w * 0.64); ++x, ++n) sum += glm::length(glm::vec3(a.at(x, y) - b.at(x, y)));
    return sum / n;
  };
  const Image calm0 = tree_at("0", "0"), calm3 = tree_at("3", "0"), windy0 = tree_at("0", ""), windy3 = tree_at("3", "");
  for (const Image* img : {&calm0, &calm3, &windy0, &windy3}) ASSERT_TRUE(is_shot(*img, 320, 180));
  EXPECT_EQ(crown_diff(calm0, calm3), 0.0) << "without wind the crown stands still";
  EXPECT_GT(crown_diff(windy0, windy3), 0.5) << "the scene's wind sways the crown";
  EXPECT_GT(crown_diff(calm0, windy0), 0.5) << "at rest the crown stands elsewhere than in the wind";
}

TEST(HeadlessView, DrawCallsDoNotGrowWithTheNumberOfTrees) {
  const fs::path root = test_dir();
  fs::remove_all(root);
  auto draws = [&](int trees, const std::string& extra, const std::string& camera = " --camera 0,120,1:0,0,0") {
    const fs::path packs = root / ("packs" + std::to_string(trees));
    if (!fs::exists(packs)) {
      const fs::path scene = write_small_scene(root / ("src" + std::to_string(trees)), trees);
      EXPECT_EQ(cook_dir(scene, packs).status, meadow::cook::CookResult::Status::Ok);
    }
    const fs::path stats = root / ("stats" + std::to_string(trees) + ".json");
    Ran r = view(packs.string() + " --headless --size 160x90" + camera + " --stats " + stats.string() + extra);
    EXPECT_EQ(r.rc, 0) << r.err;
    std::ifstream f(stats);
    auto j = nlohmann::json::parse(f);
    return std::pair{j["draw_calls"]["last"].get<int>(), j["instances_drawn"].get<int>()};
  };
  // The last frame's draws of the passes that draw the camera's picture, and of the shadow pass.
  auto pass_draws = [&](int trees, const std::string& extra, const std::string& camera) {
    const auto [all, instances] = draws(trees, extra, camera);
    std::ifstream f(root / ("stats" + std::to_string(trees) + ".json"));
    auto j = nlohmann::json::parse(f);
    int picture = 0;
    for (const char* pass : {"prepass", "opaque", "cutout", "sky"}) picture += j["pass_draw_calls"].value(pass, 0);
    EXPECT_LE(picture, all);
    return std::tuple{picture, j["pass_draw_calls"].value("shadow", 0), instances};
  };
  // The camera's passes alone, from high above where every tree is in view: the same draws for
  // 12 trees as for 60. (The sky occluder redraws in whichever frame the static pack arrives,
  // so the frame's total is not compared.)
  const std::string above = " --camera 0,120,1:0,0,0";
  auto [d12, s12, i12] = pass_draws(12, " --shadow-size 0", above);
  auto [d60, s60_none, i60] = pass_draws(60, " --shadow-size 0", above);
  EXPECT_EQ(i12, 12);
  EXPECT_EQ(i60, 60);
  EXPECT_EQ(d12, d60);
  EXPECT_EQ(s60_none, 0) << "no shadow pass without shadows";
  // With shadows (from lower down, where the shadowed ground is in view) each cascade gathers
  // its own list of what falls in its box: at most the camera's groups again per cascade (the
  // first frame draws all four), however many trees.
  const std::string lower = " --camera 0,30,-35:0,0,0";
  auto [c12, sh12, ci12] = pass_draws(12, "", lower);
  auto [c60, sh60, ci60] = pass_draws(60, "", lower);
  EXPECT_GT(sh60, 0) << "the cascades draw";
  EXPECT_LE(sh60, c60 * 4);
  EXPECT_EQ(c12, c60);
}

TEST(HeadlessView, RenderModesChangeTheImageAndSolidRestoresIt) {
  const fs::path d = test_dir();
  fs::create_directories(d);
  auto shot = [&](const std::string& press, const std::string& name) { return shot_after(press, d / name); };
  const Image solid = shot("3", "solid.png"), wire = shot("1", "wire.png"), points = shot("2", "points.png"),
              back = shot("1 3", "back.png");
  for (const Image* img : {&solid, &wire, &points, &back}) ASSERT_TRUE(is_shot(*img, 320, 180));
  EXPECT_GT(mean_abs_diff(solid, wire), 5.0);
  EXPECT_GT(mean_abs_diff(solid, points), 5.0);
  EXPECT_GT(mean_abs_diff(wire, points), 1.0);
  EXPECT_LT(mean_abs_diff(solid, back), 0.5);
}

// (Alpha to coverage on the leaf cards is not told apart here: in this small scene at this size
// a crown close-up differs between 1 and 4 samples in about 2% of its pixels with it and 1.5%
// with the plain alpha test, too close for a check that cannot pass by accident.)
TEST(HeadlessView, MultisamplingSmoothsEdgesAndStillShadesEachPixelAboutOnce) {
  const fs::path d = test_dir();
  fs::create_directories(d);
  auto shot = [&](const std::string& msaa, const std::string& name) {
    fs::remove(d / (name + ".png"));
    fs::remove(d / (name + ".json"));
    Ran r = view(cooked_scene().string() + " --headless --frames 2" + kSize + kCamera + "--msaa " + msaa +
                 " --screenshot " + (d / (name + ".png")).string() + " --stats " + (d / (name + ".json")).string());
    EXPECT_EQ(r.rc, 0) << r.err;
    std::ifstream f(d / (name + ".json"));
    return std::pair{load_png(d / (name + ".png")), nlohmann::json::parse(f)};
  };
  auto [one, one_stats] = shot("auto", "msaa1");
  auto [four, four_stats] = shot("4", "msaa4");
  ASSERT_TRUE(is_shot(one, 320, 180));
  ASSERT_TRUE(is_shot(four, 320, 180));
  EXPECT_EQ(one_stats["samples"], 1) << "auto is one sample on llvmpipe";
  EXPECT_EQ(four_stats["samples"], 4);
  // The same picture, but edges (trees against the sky, roofs) take in-between colours.
  const double diff = mean_abs_diff(one, four);
  EXPECT_GT(diff, 0.05);
  EXPECT_LT(diff, 4.0);
  auto distinct = [](const Image& img) {
    std::set<uint32_t> c;
    for (size_t i = 0; i < img.px.size(); i += 4) c.insert(uint32_t(img.px[i]) << 16 | uint32_t(img.px[i + 1]) << 8 | img.px[i + 2]);
    return c.size();
  };
  EXPECT_GT(distinct(four), distinct(one));
  // Still each pixel shaded about once: coverage is decided before shading, per sample.
  EXPECT_LT(four_stats["fragments"]["shaded"]["per_pixel"].get<double>(), 1.5);
}

TEST(HeadlessView, NightAndFogChangeTheImage) {
  const fs::path d = test_dir();
  fs::create_directories(d);
  auto shot = [&](const std::string& press, const std::string& name) { return shot_after(press, d / name); };
  const Image day = shot("3", "day.png"), fog = shot("F 7 7 7", "fog.png");
  // Night falls over seconds: 2 s a frame, four frames.
  const Image night = shot_after("N", d / "night.png", " --frames 4 --fixed-dt 2");
  for (const Image* img : {&day, &fog, &night}) ASSERT_TRUE(is_shot(*img, 320, 180));
  EXPECT_LT(night.mean(0, 0, 1, 1).g, day.mean(0, 0, 1, 1).g * 0.5f) << "night is darker";
  // Fog pulls the far terrain towards the fog colour: less saturated.
  const glm::vec3 far_day = day.mean(0.3f, 0.5f, 0.7f, 0.6f), far_fog = fog.mean(0.3f, 0.5f, 0.7f, 0.6f);
  auto sat = [](glm::vec3 c) { return std::max({c.r, c.g, c.b}) - std::min({c.r, c.g, c.b}); };
  EXPECT_LT(sat(far_fog), sat(far_day));
}

// The headless viewer has no mouse to move: what is checked is that Tab (which captures the
// mouse) leaves the camera where it was, and that C prints it.
TEST(HeadlessView, CPrintsTheCameraAndTabLeavesItWhereItWas) {
  Ran r = view(cooked_scene().string() + " --headless --frames 3" + kSize + "--camera 1,2,3:1,2,0 --press \"TAB C TAB\"");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("camera 1.000,2.000,3.000:1.000,2.000,2.000"), std::string::npos) << r.out;
}

namespace {

// The small scene with its terrain as the ground (not the house, nor the trees) and a box
// around the middle (#13), and `ground` and `clearance` changed when given.
fs::path write_bounded_scene(const fs::path& dir, const std::vector<std::string>& ground = {"Terrain"},
                             double clearance = 1.5) {
  const fs::path scene = write_small_scene(dir, 6);
  std::ifstream in(scene);
  nlohmann::json j = nlohmann::json::parse(in);
  in.close();
  j["groups"]["static"]["ground"] = ground;
  j["camera"]["bounds"] = {{"min", {-30, -5, -25}}, {"max", {30, 12, 25}}};
  j["camera"]["clearance"] = clearance;
  j["camera"]["speed"] = 6;
  std::ofstream(scene) << j.dump(1);
  return scene;
}

// That scene, cooked once for the tests of this process.
const fs::path& bounded_scene() {
  static const fs::path out = [] {
    const fs::path root = test_dir() / "bounded";
    fs::remove_all(root);
    const fs::path scene = write_bounded_scene(root / "src");
    auto r = cook_dir(scene, root / "packs");
    EXPECT_EQ(r.status, meadow::cook::CookResult::Status::Ok) << diags_text(r);
    return root / "packs";
  }();
  return out;
}

// The small scene's terrain at its vertex (xi, zi): x = 4 xi - 40, z = 4 zi - 40 (cook_fixture).
double terrain_at_vertex(int xi, int zi) { return std::sin(xi * 0.5) * std::cos(zi * 0.4); }

// Where the camera ended after `frames` frames of 0.05 s holding `keys` from `camera`.
glm::vec3 flown(const std::string& camera, const std::string& keys, int frames) {
  const fs::path stats = test_dir() / "flight.json";
  fs::create_directories(test_dir());
  fs::remove(stats);
  Ran r = view(bounded_scene().string() + " --headless --size 64x36 --fixed-dt 0.05 --frames " + std::to_string(frames) +
               " --camera " + camera + " --hold \"" + keys + "\" --stats " + stats.string());
  EXPECT_EQ(r.rc, 0) << r.err;
  std::ifstream f(stats);
  if (!f) {
    ADD_FAILURE() << "no stats from the viewer";
    return glm::vec3(NAN);
  }
  const auto p = nlohmann::json::parse(f)["camera"]["position"];
  return {p.at(0).get<float>(), p.at(1).get<float>(), p.at(2).get<float>()};
}

}  // namespace

// Free flight stays in the world: holding R (down) from 6 m up for 3 s (18 m at 6 m/s) ends
// 1.5 m above the terrain; holding W and R towards +x as well ends held at the box's x = 30,
// that far above the terrain there.
TEST(HeadlessView, TheFreeFlightCameraStaysAboveTheGroundAndInsideTheBounds) {
  // At a terrain vertex (x 4, z 4: xi = zi = 11), where the heightfield's sample is the vertex.
  const glm::vec3 down = flown("4,6,4:4,6,0", "R", 60);
  EXPECT_NEAR(down.x, 4.0f, 1e-3f);
  EXPECT_NEAR(down.z, 4.0f, 1e-3f);
  EXPECT_NEAR(down.y, terrain_at_vertex(11, 11) + 1.5, 2e-3) << "clearance 1.5 m above the terrain, not 18 m lower";

  // Down and out: from x 20 towards +x for 4 s (24 m), through x = 30 where the box ends. There
  // (between vertices xi 17 and 18 on row zi 11, on a triangle's edge) the terrain is the mean of
  // the two vertices'.
  const glm::vec3 out = flown("20,6,4:40,6,4", "W R", 80);
  EXPECT_NEAR(out.x, 30.0f, 1e-3f) << "held at the bound, not at x 44";
  EXPECT_NEAR(out.z, 4.0f, 1e-3f);
  EXPECT_NEAR(out.y, 0.5 * (terrain_at_vertex(17, 11) + terrain_at_vertex(18, 11)) + 1.5, 2e-3);

  // Up through the ceiling at 12 m.
  const glm::vec3 up = flown("0,6,-10:0,6,-20", "E", 60);
  EXPECT_NEAR(up.y, 12.0f, 1e-3f);
}

// The limits follow the packs as they are cooked again under the running viewer: the house
// becomes ground (static.mpk) and the clearance 2 m (scene.mpk), so the camera, held down over
// the house, ends 2 m above its roof (4 m) instead of 1.5 m above the terrain.
TEST(HeadlessView, TheCameraLimitsFollowReloadedPacks) {
  const fs::path d = test_dir() / "reload";
  fs::remove_all(d);
  ASSERT_EQ(cook_dir(write_bounded_scene(d / "src"), d / "packs").status, meadow::cook::CookResult::Status::Ok);
  const fs::path stats = d / "stats.json";
  Running viewer((d / "packs").string() + " --headless --size 32x18 --fixed-dt 0.05 --frames 1000000" +
                     " --camera 11,6,3:11,6,-10 --press C --hold R --stats " + stats.string(),
                 d / "viewer.out");
  ASSERT_TRUE(viewer.started());
  ASSERT_TRUE(viewer.wait_for_output("camera 11.000,6.000,3.000", std::chrono::seconds(120))) << viewer.output();
  ASSERT_EQ(cook_dir(write_bounded_scene(d / "src", {"Terrain", "House"}, 2.0), d / "packs").status,
            meadow::cook::CookResult::Status::Ok);
  EXPECT_TRUE(viewer.wait_for_output("meadow-view: reloaded static.mpk", std::chrono::seconds(120))) << viewer.output();
  EXPECT_TRUE(viewer.wait_for_output("meadow-view: reloaded scene.mpk", std::chrono::seconds(120))) << viewer.output();
  ASSERT_EQ(viewer.stop(std::chrono::seconds(120)), 0) << viewer.output();
  std::ifstream f(stats);
  ASSERT_TRUE(f) << "no stats from the viewer";
  const auto p = nlohmann::json::parse(f)["camera"]["position"];
  EXPECT_NEAR(p.at(0).get<double>(), 11.0, 1e-3);
  EXPECT_NEAR(p.at(1).get<double>(), 4.0 + 2.0, 1e-3) << "2 m above the house's roof";
}

TEST(HeadlessView, CaptureWritesEveryFrame) {
  const fs::path d = test_dir() / "frames";
  fs::remove_all(d);
  Ran r = view(cooked_scene().string() + " --headless --frames 4 --size 64x36 --capture " + d.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  for (int i = 0; i < 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    EXPECT_TRUE(is_shot(load_png(d / name), 64, 36)) << name;
  }
  EXPECT_FALSE(fs::exists(d / "frame_00004.png")) << "four frames asked for, four written";
}

TEST(HeadlessView, ACorruptPackIsRefusedWithItsName) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy(cooked_scene(), d / "packs", fs::copy_options::recursive);
  auto bytes = read_bytes(d / "packs/trees.mpk");
  bytes[bytes.size() / 2] ^= 0x40;
  std::ofstream(d / "packs/trees.mpk", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), long(bytes.size()));
  Ran r = view((d / "packs").string() + " --headless" + kSize);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("trees.mpk: error: "), std::string::npos) << r.err;
  // A chunk's checksum, or (a byte between chunks) the pack's content hash.
  EXPECT_TRUE(r.err.find("checksum") != std::string::npos || r.err.find("content hash") != std::string::npos) << r.err;

  Ran missing = view((d / "nowhere").string() + " --headless" + kSize);
  EXPECT_EQ(missing.rc, 1);
  EXPECT_NE(missing.err.find("scene.mpk: error: cannot open"), std::string::npos) << missing.err;
}

TEST(HeadlessView, AMissingTextureFallsBackToAVisibleChecker) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "src/wall.mtl", "newmtl Wall\nKd 1 1 1\nmap_Kd bricks.png\n");
  write_text(d / "src/wall.obj",
             "mtllib wall.mtl\nv -5 0 0\nv 5 0 0\nv 5 10 0\nv -5 10 0\nvt 0 0\nvt 4 0\nvt 4 4\nvt 0 4\nvn 0 0 1\n"
             "usemtl Wall\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n");
  auto c = cook_dir(d / "src/wall.obj", d / "packs");
  ASSERT_EQ(c.status, meadow::cook::CookResult::Status::Ok) << diags_text(c);
  const fs::path shot = d / "wall.png";
  Ran r = view((d / "packs").string() + " --headless" + kSize + "--camera 0,5,8:0,5,0 --screenshot " + shot.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  Image img = load_png(shot);
  ASSERT_TRUE(is_shot(img, 320, 180));
  int magenta = 0;
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x) {
      const glm::ivec3 p = img.at(x, y);
      magenta += p.r > 150 && p.b > 150 && p.g < 90;
    }
  EXPECT_GT(magenta, img.w * img.h / 10) << "the checker's magenta squares show";
}

TEST(HeadlessView, UsageErrorsExitWith2) {
  EXPECT_EQ(view("--bogus").rc, 2);
  EXPECT_EQ(view("--size 10").rc, 2);
  EXPECT_EQ(view("--press \"Q\"").rc, 2);
  EXPECT_EQ(view("--hold \"Q\"").rc, 2);
  EXPECT_EQ(view("--help").rc, 0);
  EXPECT_EQ(view("--version").rc, 0);
}

// An artist re-exports, the cooker replaces a pack atomically, and the running viewer shows
// the new pack without a restart. Every wait is on an event, with a deadline generous enough
// for a loaded machine: the scene loaded, the reload shown, the viewer's exit.
TEST(HeadlessView, AReplacedPackIsReloadedWithoutARestart) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  const fs::path scene = write_small_scene(d / "src", 6);
  ASSERT_EQ(cook_dir(scene, d / "packs").status, meadow::cook::CookResult::Status::Ok);
  const fs::path shot = d / "after.png";
  // Runs until told to stop; the camera looks down at grass. C prints the camera on the first
  // counted frame, which headless is the first with every pack in: the sign that the packs the
  // test replaces have been read (and are watched).
  Running viewer((d / "packs").string() + " --headless --size 96x54 --frames 1000000 --camera 0,10,-20:0,0,-21 --press C" +
                     " --screenshot " + shot.string(),
                 d / "viewer.out");
  ASSERT_TRUE(viewer.started());
  ASSERT_TRUE(viewer.wait_for_output("camera 0.000,10.000,-20.000", std::chrono::seconds(120))) << viewer.output();
  ASSERT_EQ(viewer.output().find("reloaded"), std::string::npos) << viewer.output();
  // The grass turns red.
  std::string mtl;
  {
    std::ifstream f(d / "src/static.mtl");
    mtl.assign(std::istreambuf_iterator<char>(f), {});
  }
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"map_Kd textures\\grass.png", ""},
                                 std::pair<std::string, std::string>{"Kd 0.3 0.6 0.2", "Kd 0.9 0.05 0.05"}}) {
    const size_t at = mtl.find(from);
    ASSERT_NE(at, std::string::npos) << "static.mtl has no '" << from << "': " << mtl;
    mtl.replace(at, from.size(), to);
  }
  write_text(d / "src/static.mtl", mtl);
  ASSERT_EQ(cook_dir(scene, d / "packs").status, meadow::cook::CookResult::Status::Ok);
  // Printed once a finished frame shows the new pack; the screenshot is of the last frame.
  EXPECT_TRUE(viewer.wait_for_output("meadow-view: reloaded static.mpk", std::chrono::seconds(120))) << viewer.output();
  // Stopped, it writes the screenshot and exits: once it has exited the file is whole.
  ASSERT_EQ(viewer.stop(std::chrono::seconds(120)), 0) << viewer.output();
  Image img = load_png(shot);
  ASSERT_TRUE(is_shot(img, 96, 54)) << viewer.output();
  const glm::vec3 c = img.mean(0.2f, 0.6f, 0.8f, 1.0f);
  EXPECT_GT(c.r, c.g * 2) << "the grass should be red now: " << c.r << "," << c.g << "," << c.b;
}

TEST(HeadlessView, OpensAnObjAndAGlbByCookingThemAndASecondOpenCooksNothing) {
  const fs::path d = test_dir() / "sources";
  fs::remove_all(d);
  fs::create_directories(d);
  // The viewer's cache of cooked sources, kept inside this test's folder (and unset however
  // the test ends).
  ::setenv("XDG_CACHE_HOME", (d / "cache").c_str(), 1);
  struct Unset {
    ~Unset() { ::unsetenv("XDG_CACHE_HOME"); }
  } unset;
  write_text(d / "ball.obj", sphere_obj("Ball", "None", 2, 0, 0, 0, 16, 8, 1));
  for (const std::string& source : {(d / "ball.obj").string(),
                                   std::string("/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb")}) {
    const std::string args = source + " --headless" + kSize + "--screenshot " + (d / "shot.png").string();
    fs::remove(d / "shot.png");  // the last source's picture is not this one's
    Ran first = view(args);
    ASSERT_EQ(first.rc, 0) << source << ": " << first.err;
    EXPECT_NE(first.err.find("cooked      model.mpk"), std::string::npos) << first.err;
    const Image img = load_png(d / "shot.png");
    ASSERT_TRUE(is_shot(img, 320, 180)) << source;
    // The model fills part of the picture: not one flat colour.
    const glm::vec3 centre = img.mean(0.4f, 0.4f, 0.6f, 0.6f), corner = img.mean(0.0f, 0.0f, 0.1f, 0.1f);
    EXPECT_GT(glm::length(centre - corner), 10.0f) << source;
    Ran second = view(args);
    ASSERT_EQ(second.rc, 0) << second.err;
    EXPECT_EQ(second.err.find("cooked "), std::string::npos) << "cooked again: " << second.err;
    EXPECT_NE(second.err.find("up to date  model.mpk"), std::string::npos) << second.err;
  }
  // A source that does not cook: the cooker's message, and exit 1.
  write_text(d / "broken.obj", "v 0 0 0\nf 1 2 3 4 5\n");
  Ran broken = view((d / "broken.obj").string() + " --headless" + kSize);
  EXPECT_EQ(broken.rc, 1) << broken.err;
  EXPECT_NE(broken.err.find("cannot cook"), std::string::npos) << broken.err;
}

TEST(HeadlessView, TheNearerOfTwoWallsAQuarterMetreApartTwoKilometresOutWinsEveryPixel) {
  // Two parallel walls 2 km from the camera, 0.25 m apart, the nearer red and smaller, the
  // farther blue and larger, with the near and far planes of a 3 km world (0.1 m, 3000 m). A
  // standard depth buffer gives both walls the same depth there and shows a mix of the two; the
  // camera's reversed float depth keeps them apart, so the red wall covers every pixel it
  // overlaps. The farther wall is written first, so that a tie goes its way.
  const fs::path d = test_dir() / "walls";
  fs::remove_all(d);
  fs::create_directories(d / "src");
  std::ostringstream obj;
  obj << "mtllib walls.mtl\nvn 0 0 1\n";  // both face the camera
  auto wall = [&](const char* name, const char* material, float half_w, float half_h, float z, int base) {
    obj << "o " << name << "\nusemtl " << material << "\n";
    for (int i = 0; i < 4; ++i)
      obj << "v " << (i == 1 || i == 2 ? half_w : -half_w) << " " << (i >= 2 ? half_h : -half_h) << " " << z << "\n";
    obj << "f " << base << "//1 " << base + 1 << "//1 " << base + 2 << "//1 " << base + 3 << "//1\n";
  };
  wall("Far", "Blue", 300.0f, 170.0f, -2000.25f, 1);
  wall("Near", "Red", 150.0f, 90.0f, -2000.0f, 5);
  const std::string text = obj.str();
  write_text(d / "src" / "walls.obj", text);
  write_text(d / "src" / "walls.mtl", "newmtl Blue\nKd 0.05 0.1 0.9\nnewmtl Red\nKd 0.9 0.08 0.05\n");
  write_text(d / "src" / "scene.json", R"({
  "format": "meadow-scene", "version": 1,
  "groups": {"static": {"sources": ["walls.obj"]}},
  "lights": [{"name": "Sun", "type": "sun", "color": [1, 1, 1], "intensity": 3, "direction": [0, -0.3, -1]}],
  "camera": {"position": [0, 0, 0], "target": [0, 0, -1], "fov_y": 10, "near": 0.1, "far": 3000}
})");
  auto r = cook_dir(d / "src" / "scene.json", d / "packs");
  ASSERT_EQ(r.status, meadow::cook::CookResult::Status::Ok) << diags_text(r);
  const fs::path shot = d / "walls.png";
  Ran v = view((d / "packs").string() + " --headless" + kSize + "--camera 0,0,0:0,0,-1 --screenshot " + shot.string());
  ASSERT_EQ(v.rc, 0) << v.err;
  const Image img = load_png(shot);
  ASSERT_TRUE(is_shot(img, 320, 180));
  // With a 10 degree view the red wall spans x within 150 / (2000 tan 5 deg) / (16/9) = 0.43 of
  // the half-width and y within 0.51 of the half-height around the centre; look inside that.
  int red = 0, n = 0;
  for (int y = int(img.h * 0.28); y < int(img.h * 0.72); ++y)
    for (int x = int(img.w * 0.30); x < int(img.w * 0.70); ++x, ++n) {
      const glm::ivec3 c = img.at(x, y);
      red += c.r > c.b + 40;
    }
  EXPECT_EQ(red, n) << "pixels of the blue wall show through the red one in front of it";
  // And the blue wall is there, around it (the test would prove nothing without it).
  const glm::vec3 left = img.mean(0.05f, 0.3f, 0.15f, 0.7f);
  EXPECT_GT(left.b, left.r + 40) << left.r << "," << left.g << "," << left.b;
}
