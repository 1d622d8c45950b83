// The viewer in a window, under Xvfb: the panel (F1) is drawn there, and only there.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>

#include "headless_util.h"

using namespace meadow::test;

namespace {

constexpr int kW = 640, kH = 360;

bool have_xvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

// The small scene after a few frames at a fixed step, in a window (under its own Xvfb) or
// headless, written to `name` (the caller asserts is_shot on it).
Image shot(bool window, const std::string& press, const std::string& name) {
  const fs::path png = test_dir() / name;
  fs::create_directories(test_dir());
  fs::remove(png);  // a picture left by an earlier run is not this one
  const std::string args = cooked_scene().string() + " --size 640x360 --frames 12 --fixed-dt 0.02 --seed 3" + kCamera +
                           (press.empty() ? "" : " --press \"" + press + "\"") + " --screenshot " + png.string();
  const std::string view = view_command(args);
  const std::string cmd = (window ? "xvfb-run -a -s '-screen 0 1280x720x24' " + view : view + " --headless") + " >" +
                          (test_dir() / (name + ".log")).string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  return load_png(png);
}

// The panel's corner, the top right, where it stands at this size.
glm::vec3 panel_corner(const Image& img) { return img.mean(0.70f, 0.05f, 0.95f, 0.45f); }
// The bottom left, which the panel leaves to the scene.
glm::vec3 scene_corner(const Image& img) { return img.mean(0.02f, 0.85f, 0.30f, 0.98f); }

}  // namespace

TEST(Window, ThePanelIsDrawnInAWindowAndNotHeadless) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run is not installed (scripts/setup.sh installs it)";
  const Image headless = shot(false, "", "headless.png");
  const Image window = shot(true, "", "window.png");
  const Image hidden = shot(true, "F1", "window_f1.png");
  ASSERT_TRUE(is_shot(headless, kW, kH));
  ASSERT_TRUE(is_shot(window, kW, kH));
  ASSERT_TRUE(is_shot(hidden, kW, kH));
  // The panel: dark, translucent, over the scene in the window's corner.
  EXPECT_GT(glm::length(panel_corner(window) - panel_corner(headless)), 30.0f)
      << "no panel in the window's top right corner";
  // F1 hides it: the window's corner is the headless frame's again; the scene beside the
  // panel is the same frame either way.
  EXPECT_LT(glm::length(panel_corner(hidden) - panel_corner(headless)), 4.0f) << "F1 left the panel shown";
  EXPECT_LT(glm::length(scene_corner(window) - scene_corner(headless)), 4.0f);
}
