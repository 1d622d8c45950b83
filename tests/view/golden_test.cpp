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
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../cook/cook_fixture.h"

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

// The default scene, cooked once per test process into the build (incremental: quick).
const fs::path& default_scene() {
  static const fs::path out = [] {
    const fs::path dir = fs::path(MEADOW_GOLDEN_OUT) / "scene";
    cook::CookSettings st;
    st.input = fs::path(MEADOW_SOURCE_DIR) / "assets_src/countryside/scene.json";
    st.out_dir = dir;
    st.jobs = 2;
    const cook::CookResult r = cook::cook(st);
    EXPECT_EQ(r.status, cook::CookResult::Status::Ok) << diags_text(r);
    return dir;
  }();
  return out;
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

}  // namespace
