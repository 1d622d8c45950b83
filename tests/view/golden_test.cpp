// Golden images: the default scene, rendered headless at 480x270 with fixed time, seed, camera
// and one sample per pixel, against the images in tests/golden/. Compared by Filament's rule:
// a view fails when more than 0.1% of its pixels differ by more than 5/255 in some channel.
//
// - On failure the actual image and a diff (grey: the difference x4; magenta: beyond the
//   tolerance) are written to <build>/golden/, and the failure names them.
// - The goldens record the GL renderer they were made on (tests/golden/RENDERER.txt). On
//   another renderer the comparison is skipped, saying so: another rasterizer's images differ
//   in ways that say nothing about a regression.
// - scripts/bless_goldens.sh (MEADOW_BLESS_GOLDENS=1) rewrites them after an intended change.
// Also here: the world has no edge (DefaultWorld), and the look against Blender's own renders of
// the scene from the views of assets_src/look/views.json (Look), which holds on any renderer: it
// is a goal, not a golden.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <glm/glm.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "../cook/cook_fixture.h"
#include "default_scene.h"

#include <stb_image.h>
#include <stb_image_write.h>

using namespace meadow;
using namespace meadow::test;

namespace {

struct View {
  const char* name;
  const char* args;  // beyond the common ones (time, seed, size, samples, step)
};

// Time steps half a second a frame: N's 5 s change is over after 11 frames; P's rain is in
// after 2 and the ground is wet after 8.
const View kViews[] = {
    {"day", ""},
    {"night", "--press N --frames 12"},
    {"night_lights_off", "--press \"N L\" --frames 13"},
    // The barn's lantern at night, its light kept in by the walls but for the open doors.
    {"night_barn", "--press N --frames 12 --camera -1,3.5,-5:-14,1,-12"},
    {"dusk", "--press N --frames 6"},  // 2.5 s into the change: the sky half way
    {"fog_low", "--press F --frames 2"},
    {"fog_high", "--press \"F 7 7 7 7 7 7\" --frames 8"},
    {"rain", "--press P --frames 9"},
    {"wireframe", "--press 1 --frames 2"},
    {"points", "--press 2 --frames 2"},
    {"shadow_maps", "--press M --frames 2"},
    {"tour", "--press 0 --frames 21"},  // 10 s along the tour
    {"balloon", "--camera 44,27,7:30,23.5,0"},
    {"tree_leaves_and_shadow", "--camera 30,5,6.5:25.2,2.4,11.4"},
    {"snow", "--press K --frames 41"},  // 20 s of snow: settled
    {"lake", "--camera -2,1.2,24:-4,1.5,5"},  // from its shore: the barn and the house mirrored
    {"boats", "--camera 4,1.6,24:-2,-0.6,16 --frames 13"},  // two rowing boats on the lake, 6 s round it
    // A storm's first strike (seed 1: 3.07 s in, 1.1 km off), in its flash, looking its way.
    {"storm_flash", "--press T --fixed-dt 0.05 --frames 62 --camera 27,8,-3.5:-40,40,71.5"},
    // The house's chimney smoking, from the east (the wind blows it towards the camera's left).
    {"smoke", "--camera 24,5,-12:9.5,9,-1.1"},
    // The campfire at night: its flames, sparks and smoke, lit by its flickering light.
    {"campfire_night", "--press N --frames 12 --camera -11,2.2,-2:-17,0.8,2"},
};

// gtest prints a parameter by this: the view's name rather than its bytes.
[[maybe_unused]] void PrintTo(const View& v, std::ostream* os) { *os << v.name; }

const char* kCommon = " --headless --size 480x270 --msaa 1 --shadow-size 1024 --seed 1 --time 0 --fixed-dt 0.5 ";

struct Rgba {
  int w = 0, h = 0;
  std::vector<uint8_t> px;
};

Rgba read_png(const fs::path& p) {
  Rgba img;
  int c = 0;
  if (stbi_uc* data = stbi_load(p.c_str(), &img.w, &img.h, &c, 4)) {
    img.px.assign(data, data + size_t(img.w) * img.h * 4);
    stbi_image_free(data);
  }
  return img;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  std::string t = s.str();
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  return t;
}

class Golden : public ::testing::TestWithParam<View> {};

TEST_P(Golden, ViewMatchesItsGolden) {
  const View& v = GetParam();
  const fs::path out_dir = fs::path(MEADOW_GOLDEN_OUT), golden_dir = fs::path(MEADOW_SOURCE_DIR) / "tests/golden";
  fs::create_directories(out_dir);
  const fs::path actual = out_dir / (std::string(v.name) + ".actual.png");
  const fs::path diff = out_dir / (std::string(v.name) + ".diff.png");
  const fs::path stats = out_dir / (std::string(v.name) + ".stats.json");
  fs::remove(actual);
  fs::remove(diff);
  fs::remove(stats);
  const std::string cmd = std::string("ASAN_OPTIONS=detect_leaks=0 timeout 300 ") + MEADOW_VIEW_EXE + " " +
                          default_scene().string() + kCommon + v.args + " --screenshot " + actual.string() +
                          " --stats " + stats.string() + " > " + (out_dir / (std::string(v.name) + ".log")).string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << read_text(out_dir / (std::string(v.name) + ".log"));
  const Rgba got = read_png(actual);
  ASSERT_EQ(got.w, 480) << actual << " is missing or not the size asked for";
  ASSERT_EQ(got.h, 270) << actual;
  std::string renderer;
  {
    std::ifstream f(stats);
    ASSERT_TRUE(f) << stats;
    renderer = nlohmann::json::parse(f).at("renderer").get<std::string>();
  }
  ASSERT_FALSE(renderer.empty());

  const fs::path golden = golden_dir / (std::string(v.name) + ".png");
  if (const char* bless = std::getenv("MEADOW_BLESS_GOLDENS"); bless && *bless == '1') {
    fs::create_directories(golden_dir);
    stbi_write_png_compression_level = 9;  // committed: small beats fast
    ASSERT_NE(stbi_write_png(golden.c_str(), got.w, got.h, 4, got.px.data(), got.w * 4), 0) << golden;
    std::ofstream(golden_dir / "RENDERER.txt") << renderer << "\n";
    std::printf("blessed %s (%s)\n", golden.c_str(), renderer.c_str());
    return;
  }

  const std::string made_on = read_text(golden_dir / "RENDERER.txt");
  ASSERT_FALSE(made_on.empty()) << "tests/golden/RENDERER.txt is missing: bless the goldens (scripts/bless_goldens.sh)";
  if (made_on != renderer)
    GTEST_SKIP() << "the goldens were made on '" << made_on << "'; this is '" << renderer
                 << "': comparison skipped, not passed";
  const Rgba want = read_png(golden);
  ASSERT_FALSE(want.px.empty()) << golden << " is missing: bless the goldens (scripts/bless_goldens.sh)";
  ASSERT_EQ(want.w, got.w) << golden;
  ASSERT_EQ(want.h, got.h) << golden;

  size_t beyond = 0;
  int worst = 0;
  std::vector<uint8_t> d(got.px.size());
  for (size_t i = 0; i < got.px.size(); i += 4) {
    int m = 0;
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(int(got.px[i + c]) - int(want.px[i + c])));
    worst = std::max(worst, m);
    const bool bad = m > 5;
    beyond += bad;
    const uint8_t g = uint8_t(std::min(255, m * 4));
    d[i + 0] = bad ? 255 : g;
    d[i + 1] = bad ? 0 : g;
    d[i + 2] = bad ? 255 : g;
    d[i + 3] = 255;
  }
  const size_t pixels = got.px.size() / 4, allowed = pixels / 1000;
  if (beyond > allowed) {
    ASSERT_NE(stbi_write_png(diff.c_str(), got.w, got.h, 4, d.data(), got.w * 4), 0);
    ADD_FAILURE() << v.name << ": " << beyond << " pixels differ by more than 5/255 (at most " << allowed
                  << " may; the worst by " << worst << "/255).\n  actual: " << actual << "\n  diff:   " << diff
                  << "\n  golden: " << golden << "\nAn intended change? Re-bless with scripts/bless_goldens.sh.";
  } else {
    fs::remove(actual);  // passed: nothing to look at
  }
}

INSTANTIATE_TEST_SUITE_P(DefaultScene, Golden, ::testing::ValuesIn(kViews),
                         [](const ::testing::TestParamInfo<View>& p) { return std::string(p.param.name); });

// ---- The world has no edge ------------------------------------------------------------------

// The default scene's sky, settings and lights over a world of nothing in range: a speck of
// ground kilometres beyond the far plane. What the sky shows along a direction there is "bare
// sky", the colour a view must never show below the horizon in the real world.
const fs::path& empty_world() {
  static const fs::path out = [] {
    const fs::path src = fs::path(MEADOW_SOURCE_DIR) / "assets_src/countryside";
    const fs::path dir = fs::path(MEADOW_GOLDEN_OUT) / "empty_world";
    fs::create_directories(dir / "src");
    nlohmann::json scene = nlohmann::json::parse(std::ifstream(src / "scene.json"));
    for (auto& [time, faces] : scene["sky"].items())
      if (faces.is_object())
        for (auto& [face, path] : faces.items()) path = (src / path.get<std::string>()).string();
    scene["groups"] = {{"static", {{"sources", {"speck.obj"}}}}};
    scene["camera"].erase("bounds");
    write_text(dir / "src/speck.obj", "v 0 -20000 0\nv 1 -20000 0\nv 0 -20000 1\nf 1 3 2\n");
    write_text(dir / "src/scene.json", scene.dump(1));
    cook::CookSettings st;
    st.input = dir / "src/scene.json";
    st.out_dir = dir / "packs";
    const cook::CookResult r = cook::cook(st);
    EXPECT_EQ(r.status, cook::CookResult::Status::Ok) << diags_text(r);
    return st.out_dir;
  }();
  return out;
}

// Eight views 45 degrees apart, pitched 10 degrees down, from `eye` (the viewer keeps it in the
// scene's bounds and above its ground): the left arrow held, a frame every half second at 90
// degrees a second. Written to `dir` as frame_00000.png ... frame_00007.png.
constexpr int kWorldW = 96, kWorldH = 54, kTurns = 8;
void eight_views(const fs::path& packs, const glm::vec3& eye, const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  const glm::vec3 target = eye + glm::vec3(10.0f, -10.0f * std::tan(glm::radians(10.0f)), 0.0f);
  char cam[160];
  std::snprintf(cam, sizeof cam, "%g,%g,%g:%g,%g,%g", eye.x, eye.y, eye.z, target.x, target.y, target.z);
  const std::string cmd = std::string("ASAN_OPTIONS=detect_leaks=0 timeout 300 ") + MEADOW_VIEW_EXE + " " +
                          packs.string() + " --headless --size " + std::to_string(kWorldW) + "x" + std::to_string(kWorldH) +
                          " --msaa 1 --shadow-size 0 --time 0 --fixed-dt 0.5 --frames " + std::to_string(kTurns) +
                          " --hold left --camera " + cam + " --capture " + dir.string() + " > " + dir.string() +
                          ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << read_text(dir.string() + ".log");
}

// From a grid of places in the valley, on the ground, 40 m up and at the camera's ceiling (95 m,
// 80 m over the valley's rim), in eight directions:
// below the horizon every pixel shows the world (terrain, trees, haze over far land), none the
// bare sky. The horizon of a view pitched down by 10 degrees is the row at tan 10 / tan 30 of
// the half height above the middle; two rows of margin below it.
TEST(DefaultWorld, NoViewFromTheValleyShowsBareSkyBelowTheHorizon) {
  const fs::path out = fs::path(MEADOW_GOLDEN_OUT) / "world";
  ASSERT_NO_FATAL_FAILURE(eight_views(empty_world(), glm::vec3(0, 50, 0), out / "bare"));
  std::vector<Rgba> bare;
  for (int i = 0; i < kTurns; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    bare.push_back(read_png(out / "bare" / name));
    ASSERT_EQ(bare.back().w, kWorldW) << out / "bare" / name << " is missing or not the size asked for";
    ASSERT_EQ(bare.back().h, kWorldH);
  }
  const float horizon_ndc = std::tan(glm::radians(10.0f)) / std::tan(glm::radians(30.0f));
  const int first_row = int(std::ceil((1.0f - horizon_ndc) * 0.5f * kWorldH)) + 2;
  // The middle and the four corners of the camera's box, near its edges (where the valley's own
  // terrain ends and the land around it begins).
  const glm::vec2 places[] = {{0, 0}, {-44, -44}, {44, -44}, {-44, 44}, {44, 44}};
  const float heights[] = {0.0f, 40.0f, 95.0f};  // the ground (clamped up to it) ... the ceiling
  int views = 0;
  for (const glm::vec2& p : places)
    for (float y : heights) {
      char label[64];
      std::snprintf(label, sizeof label, "at_%g_%g_%g", p.x, y, p.y);
      ASSERT_NO_FATAL_FAILURE(eight_views(default_scene(), glm::vec3(p.x, y, p.y), out / label));
      for (int i = 0; i < kTurns; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", i);
        const Rgba got = read_png(out / label / name);
        ASSERT_EQ(got.w, kWorldW) << out / label / name << " is missing or not the size asked for";
        ASSERT_EQ(got.h, kWorldH);
        // A pixel shows the bare sky when it and a neighbour (right, below or diagonally below)
        // both match it: one pixel alone can match by chance (a birch's white bark 45 m off is
        // the colour of the sky behind it at this size), while a gap in the world spans more.
        auto matches = [&](int row, int x) {
          if (x < 0 || x >= kWorldW || row >= kWorldH) return false;
          const size_t k = (size_t(row) * kWorldW + x) * 4;
          int d = 0;
          for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(got.px[k + c]) - int(bare[size_t(i)].px[k + c])));
          return d <= 2;
        };
        int bare_pixels = 0;
        for (int row = first_row; row < kWorldH; ++row)
          for (int x = 0; x < kWorldW; ++x)
            bare_pixels += matches(row, x) && (matches(row, x + 1) || matches(row + 1, x - 1) ||
                                               matches(row + 1, x) || matches(row + 1, x + 1));
        EXPECT_EQ(bare_pixels, 0) << "view " << i << " (" << 45 * i << " degrees turned) " << label << ": "
                                  << out / label / name;
        ++views;
      }
    }
  EXPECT_EQ(views, 5 * 3 * kTurns);
}

// ---- The look: what the artist sees in Blender ----------------------------------------------

struct Luma {
  int w = 0, h = 0;
  std::vector<double> v;  // row-major
  double at(int x, int y) const { return v[size_t(y) * w + x]; }
};

// Luma (Rec. 709 weights, on the images' sRGB values) of `img` scaled to 1/4 by 4x4 means.
Luma quarter_luma(const Rgba& img) {
  Luma out{img.w / 4, img.h / 4, {}};
  out.v.resize(size_t(out.w) * out.h);
  for (int y = 0; y < out.h; ++y)
    for (int x = 0; x < out.w; ++x) {
      double sum = 0;
      for (int dy = 0; dy < 4; ++dy)
        for (int dx = 0; dx < 4; ++dx) {
          const uint8_t* p = &img.px[(size_t(y * 4 + dy) * img.w + x * 4 + dx) * 4];
          sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        }
      out.v[size_t(y) * out.w + x] = sum / 16.0;
    }
  return out;
}

// Mean SSIM of two images of one size over every 7x7 window (population variances;
// C1 = (0.01 * 255)^2, C2 = (0.03 * 255)^2).
double ssim7(const Luma& a, const Luma& b) {
  constexpr int kWin = 7;
  const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2), n = kWin * kWin;
  double total = 0;
  int windows = 0;
  for (int y = 0; y + kWin <= a.h; ++y)
    for (int x = 0; x + kWin <= a.w; ++x) {
      double ma = 0, mb = 0;
      for (int j = 0; j < kWin; ++j)
        for (int i = 0; i < kWin; ++i) {
          ma += a.at(x + i, y + j);
          mb += b.at(x + i, y + j);
        }
      ma /= n;
      mb /= n;
      double va = 0, vb = 0, cov = 0;
      for (int j = 0; j < kWin; ++j)
        for (int i = 0; i < kWin; ++i) {
          const double da = a.at(x + i, y + j) - ma, db = b.at(x + i, y + j) - mb;
          va += da * da;
          vb += db * db;
          cov += da * db;
        }
      va /= n;
      vb /= n;
      cov /= n;
      total += (2 * ma * mb + c1) * (2 * cov + c2) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      ++windows;
    }
  return total / windows;
}

// A view of the look (assets_src/look/views.json): a camera, a time of day, Blender's render of
// it, and what it asserts: the goal, or its floor when it has one.
struct LookView {
  std::string name, camera, time;
  fs::path reference;
  bool has_floor = false;
  double ssim_floor = 0, mad_ceiling = 0;
};

struct LookViews {
  double goal_ssim = 0, goal_mad = 0;
  // A night view's goal (#26: report its figures, aim for this MAD; no SSIM asked): none, the day's.
  std::optional<double> night_goal_mad;
  std::vector<LookView> views;
  bool meets_goal(const LookView& v, double ssim, double mad) const {
    if (v.time == "night" && night_goal_mad) return mad <= *night_goal_mad;
    return ssim >= goal_ssim && mad <= goal_mad;
  }
};

LookViews read_look_views(const fs::path& file) {
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
  LookViews out{j.at("goal").at("ssim").get<double>(), j.at("goal").at("mad").get<double>(), {}, {}};
  if (j.contains("night_goal")) out.night_goal_mad = j["night_goal"].at("mad").get<double>();
  for (const auto& v : j.at("views")) {
    LookView view{v.at("name").get<std::string>(), v.at("camera").get<std::string>(),
                  v.value("time", std::string("day")), file.parent_path() / v.at("reference").get<std::string>()};
    if (v.contains("floor")) {
      view.has_floor = true;
      view.ssim_floor = v["floor"].at("ssim").get<double>();
      view.mad_ceiling = v["floor"].at("mad").get<double>();
    }
    out.views.push_back(view);
  }
  return out;
}

// The viewer's options for a time of day: the day is where the viewer starts; N starts the 5 s
// change to the night, over after 11 frames at half a second a frame (as the night golden).
std::string time_options(const std::string& time) {
  if (time == "day") return "";
  if (time == "night") return "--press N --fixed-dt 0.5 --frames 12";
  ADD_FAILURE() << "unknown time of day '" << time << "' (views.json)";
  return "";
}

struct LookFigures {
  double ssim = 0, mad = 0;
};

// `got` against `want` as ../shared/tools/fidelity.py measures them.
LookFigures look_figures(const Rgba& got, const Rgba& want) {
  LookFigures f;
  f.ssim = ssim7(quarter_luma(got), quarter_luma(want));
  double diff = 0;
  for (size_t i = 0; i < got.px.size(); i += 4)
    for (int c = 0; c < 3; ++c) diff += std::abs(int(got.px[i + c]) - int(want.px[i + c]));
  f.mad = diff / (double(got.px.size()) / 4 * 3);
  return f;
}

// Where the viewer and the packs come from: the build's, unless MEADOW_LOOK_VIEWER or
// MEADOW_LOOK_PACKS name others (scripts/look_views.sh measures any build so).
std::string look_viewer() {
  const char* v = std::getenv("MEADOW_LOOK_VIEWER");
  return v && *v ? v : MEADOW_VIEW_EXE;
}
// Options added to every view's command line (MEADOW_LOOK_ARGS): the look under other settings,
// such as the shadow maps a GPU gets (--shadow-size 2048) rather than the software renderer's.
std::string look_args() {
  const char* a = std::getenv("MEADOW_LOOK_ARGS");
  return a && *a ? std::string(" ") + a : std::string();
}
fs::path look_packs() {
  const char* p = std::getenv("MEADOW_LOOK_PACKS");
  return p && *p ? fs::path(p) : default_scene();
}

// Every view of assets_src/look/views.json, at the reference's size and with 4 samples, against
// Blender's own Cycles render of it (blender/render_reference.py; the default view's is
// author_countryside.py's assets_src/countryside_reference.png): the look goal of #9 and #26,
// measured as ../shared/tools/fidelity.py does. Prints a line a view and the mean.
// The default view asserts the goal. Every other view asserts only its floor from views.json:
// a regression guard (its figures when it was added, minus 0.01 SSIM, plus 0.5 MAD), not the
// goal; most views do not meet the goal yet (#26), and the lines say which do.
TEST(Look, EveryViewIsCloseToBlendersRender) {
  const fs::path out_dir = fs::path(MEADOW_GOLDEN_OUT) / "look";
  fs::create_directories(out_dir);
  const LookViews look = read_look_views(fs::path(MEADOW_SOURCE_DIR) / "assets_src/look/views.json");
  ASSERT_GE(look.views.size(), 8u);
  if (!look_args().empty()) std::printf("look: viewer options%s (MEADOW_LOOK_ARGS)\n", look_args().c_str());
  std::printf("look: %-14s %9s %8s  %s\n", "view", "SSIM(1/4)", "MAD/255", "asserts");
  double ssim_sum = 0, mad_sum = 0;
  int meet = 0;
  for (const LookView& v : look.views) {
    const fs::path actual = out_dir / (v.name + ".actual.png"), log = out_dir / (v.name + ".log");
    fs::remove(actual);
    const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 timeout 300 " + look_viewer() + " " + look_packs().string() +
                            // Blender renders no smoke or fire (its emitters are empties): none here either.
                            // And its trees stand at rest: the wind's sway moves a crown a few metres off
                            // by several pixels (forest_edge: SSIM 0.78 in the wind, 0.86 calm).
                            " --headless --size 640x360 --msaa 4 --smoke off --wind 0 --camera " + v.camera + " " + time_options(v.time) + look_args() +
                            " --screenshot " + actual.string() + " > " + log.string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << read_text(log);
    const Rgba got = read_png(actual), want = read_png(v.reference);
    ASSERT_EQ(got.w, 640) << actual << " is missing or not the size asked for";
    ASSERT_EQ(got.h, 360) << actual;
    ASSERT_EQ(want.w, 640) << v.reference << " is missing or not 640x360";
    ASSERT_EQ(want.h, 360) << v.reference;
    const LookFigures f = look_figures(got, want);
    ssim_sum += f.ssim;
    mad_sum += f.mad;
    const bool goal = look.meets_goal(v, f.ssim, f.mad);
    meet += goal;
    char asserts[96];
    if (v.has_floor)
      std::snprintf(asserts, sizeof asserts, "floor >= %.4f, <= %.2f (a guard); goal %s", v.ssim_floor, v.mad_ceiling,
                    goal ? "met" : "not met");
    else
      std::snprintf(asserts, sizeof asserts, "the goal: %s", goal ? "met" : "NOT MET");
    std::printf("look: %-14s %9.4f %8.2f  %s\n", v.name.c_str(), f.ssim, f.mad, asserts);
    const double min_ssim = v.has_floor ? v.ssim_floor : look.goal_ssim;
    const double max_mad = v.has_floor ? v.mad_ceiling : look.goal_mad;
    EXPECT_GE(f.ssim, min_ssim) << v.name << ": the view's structure has drifted from Blender's render: " << actual;
    EXPECT_LE(f.mad, max_mad) << v.name << ": the view's colours have drifted from Blender's render: " << actual;
  }
  const double n = double(look.views.size());
  char night[48] = "";
  if (look.night_goal_mad) std::snprintf(night, sizeof night, "; at night MAD <= %.0f", *look.night_goal_mad);
  std::printf("look: %-14s %9.4f %8.2f  %d of %zu views meet the goal (SSIM >= %.2f, MAD <= %.0f%s)\n", "mean",
              ssim_sum / n, mad_sum / n, meet, look.views.size(), look.goal_ssim, look.goal_mad, night);
}

}  // namespace
