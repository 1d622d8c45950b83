// The viewer never freezes and always answers (issue #28, part 1), on the default scene:
// wireframe and points cost what solid costs from anywhere in the camera's box; SIGTERM ends a
// viewer in the middle of a long frame within a second, and a second signal at once; seeded
// random key presses with movement held always end by themselves.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <algorithm>
#include <fstream>
#include <limits>
#include <meadow/pack/reader.h>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "default_scene.h"
#include "headless_util.h"

using namespace meadow;
using namespace meadow::test;
using Clock = std::chrono::steady_clock;

namespace {

struct Box {
  glm::vec3 lo, hi;
};

// The scene pack's camera box: where a user may fly.
Box camera_box(const fs::path& scene) {
  auto p = pack::Pack::open(scene / "scene.mpk");
  if (!p.ok()) {
    ADD_FAILURE() << p.error().describe();
    return {};
  }
  const pack::CameraBounds* b = p->single<pack::CameraBounds>();
  if (!b) {
    ADD_FAILURE() << "the default scene has no camera box";
    return {};
  }
  return {glm::vec3(b->min[0], b->min[1], b->min[2]), glm::vec3(b->max[0], b->max[1], b->max[2])};
}

// `n` cameras from a seeded generator: half in and over the valley (where the landscape's big
// tiles pass the camera), half anywhere in the box; each looking a random way, from 35 degrees
// down to 15 up. A camera under the ground is lifted onto it by the viewer, as in flight.
std::vector<std::string> random_cameras(const Box& box, int n, uint32_t seed) {
  std::mt19937 rng(seed);
  auto uniform = [&](float a, float b) { return a + (b - a) * float(rng() % 100000) / 100000.0f; };
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) {
    glm::vec3 p;
    if (i % 2 == 0) {
      p = glm::vec3(uniform(-60, 60), uniform(0.5f, 30), uniform(-60, 60));
    } else {
      p = glm::vec3(uniform(box.lo.x, box.hi.x), uniform(box.lo.y, std::min(box.hi.y, box.lo.y + 150)),
                    uniform(box.lo.z, box.hi.z));
    }
    p = glm::clamp(p, box.lo, box.hi);
    const float yaw = uniform(0, 6.2831853f), pitch = glm::radians(uniform(-35, 15));
    const glm::vec3 t = p + glm::vec3(std::cos(yaw) * std::cos(pitch), std::sin(pitch), std::sin(yaw) * std::cos(pitch));
    char line[160];
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f:%.3f,%.3f,%.3f", p.x, p.y, p.z, t.x, t.y, t.z);
    out.emplace_back(line);
  }
  return out;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream f(p);
  if (!f) {
    ADD_FAILURE() << p << " was not written";
    return nlohmann::json::object();
  }
  return nlohmann::json::parse(f);
}

// The camera's own passes of one frame: what the mode changes (the shadow cascades and the sky
// occluder are the same in every mode, and a frame need not redraw them).
double camera_passes(const nlohmann::json& by_pass) {
  double sum = 0;
  for (const char* name : {"prepass", "opaque", "cutout", "sky"})
    if (by_pass.contains(name)) sum += by_pass.at(name).get<double>();
  return sum;
}

}  // namespace

// Each camera is drawn three times in a row, solid, wireframe and points, in one viewer, so that
// the three frames it compares meet the machine alike; the whole round twice, each figure the
// better of its two (a software rasterizer compiles a shader variant the first time a state
// needs it, in whichever frame that is). The fills (fragment shader invocations, the driver's
// count, which no other load changes) must be within 2x of solid's at every camera. The camera
// passes' GPU time is the machine's, shared: over the cameras its median ratio must be within
// 2x, and no camera's beyond 4x (give or take 5 ms): drawn as lines, wireframe took 80 times
// solid's time from the default camera and 1,700 times from the valley's east side. The worst
// ratios are printed; scripts/bench.sh modes measures them on a quiet machine.
TEST(Responsive, WireframeAndPointsCostWhatSolidCostsFromAnywhereInTheBox) {
  const fs::path d = test_dir() / "modes";
  fs::remove_all(d);
  fs::create_directories(d);
  const std::vector<std::string> cameras = random_cameras(camera_box(default_scene()), 40, 28);
  ASSERT_EQ(cameras.size(), 40u);
  constexpr int kRounds = 2;
  std::ofstream views(d / "views.txt");
  for (int round = 0; round < kRounds; ++round)
    for (const std::string& c : cameras) views << c << "\n" << c << "\n" << c << "\n";
  views.close();
  std::string presses;
  for (size_t i = 0; i < kRounds * cameras.size(); ++i) presses += "3 1 2 ";
  const fs::path stats = d / "stats.json";
  const Ran r = view(default_scene().string() + " --headless --size 160x90 --views " + (d / "views.txt").string() +
                     " --press \"" + presses + "\" --stats " + stats.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::json j = read_json(stats);
  const nlohmann::json& frames = j.at("per_frame");
  ASSERT_EQ(frames.size(), 3 * kRounds * cameras.size());
  const char* names[3] = {"solid", "wireframe", "points"};
  double worst[3] = {1, 0, 0};
  std::vector<double> ratios[3];
  for (size_t c = 0; c < cameras.size(); ++c) {
    double fill[3], ms[3];
    for (int m = 0; m < 3; ++m) {
      fill[m] = ms[m] = std::numeric_limits<double>::max();
      for (size_t round = 0; round < kRounds; ++round) {
        const nlohmann::json& f = frames.at(3 * (round * cameras.size() + c) + size_t(m));
        fill[m] = std::min(fill[m], camera_passes(f.at("pass_invocations")));
        ms[m] = std::min(ms[m], camera_passes(f.at("gpu_ms")));
      }
    }
    for (int m = 1; m < 3; ++m) {
      EXPECT_LE(fill[m], 2 * fill[0]) << names[m] << " fills " << fill[m] << " fragments against solid's " << fill[0]
                                      << " at --camera " << cameras[c];
      EXPECT_LE(ms[m], 4 * ms[0] + 5.0) << names[m] << " takes " << ms[m] << " ms against solid's " << ms[0]
                                        << " at --camera " << cameras[c];
      ratios[m].push_back(ms[m] / std::max(ms[0], 1.0));
      if (ms[0] >= 10) worst[m] = std::max(worst[m], ms[m] / ms[0]);
    }
  }
  for (int m = 1; m < 3; ++m) {
    std::sort(ratios[m].begin(), ratios[m].end());
    EXPECT_LE(ratios[m][ratios[m].size() / 2], 2.0) << names[m] << "'s median camera-pass time against solid's";
  }
  std::printf("camera-pass time against solid's: median wireframe %.2fx, points %.2fx; worst where solid's is 10 ms"
              " or more: wireframe %.2fx, points %.2fx\n",
              ratios[1][ratios[1].size() / 2], ratios[2][ratios[2].size() / 2], worst[1], worst[2]);
}

namespace {
// A long frame: the default scene at 3840x2160 takes seconds a frame on llvmpipe (a GPU runs
// through them between signals; the tests say so where it matters).
const char* kLongFrames = " --headless --size 3840x2160 --msaa 1 --frames 1000000 ";

// Starts the viewer on long frames and waits until its first frame is done (it says "loaded"),
// then a little into the second.
void start_long_frames(Running& v) {
  ASSERT_TRUE(v.started());
  ASSERT_TRUE(v.wait_for_output("meadow-view: loaded", std::chrono::seconds(240))) << v.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
}
}  // namespace

TEST(Responsive, SigtermInTheMiddleOfALongFrameEndsTheViewerWithinASecond) {
  const fs::path d = test_dir() / "sigterm";
  fs::remove_all(d);
  Running v(default_scene().string() + kLongFrames + "--screenshot " + (d / "shot.png").string(), d / "log");
  ASSERT_NO_FATAL_FAILURE(start_long_frames(v));
  const auto sent = Clock::now();
  const int rc = v.stop(std::chrono::seconds(30));
  const double took = std::chrono::duration<double>(Clock::now() - sent).count();
  EXPECT_LE(took, 1.0) << v.output();
  EXPECT_NE(v.output().find("meadow-view: stopped by SIGTERM"), std::string::npos) << v.output();
  // In the middle of a frame (or of writing the screenshot after it) it exits without the
  // screenshot, as 128 + SIGTERM; between frames (a fast renderer) it writes it and exits 0.
  // Either way, no half-written file.
  if (v.output().find("in the middle of a frame") != std::string::npos ||
      v.output().find("while writing its output") != std::string::npos) {
    EXPECT_EQ(rc, 128 + SIGTERM);
    EXPECT_FALSE(fs::exists(d / "shot.png"));
  } else {
    EXPECT_EQ(rc, 0) << v.output();
    EXPECT_TRUE(fs::exists(d / "shot.png"));
  }
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(Responsive, ASecondSignalEndsTheViewerAtOnce) {
  const fs::path d = test_dir() / "sigterm_twice";
  fs::remove_all(d);
  Running v(default_scene().string() + kLongFrames, d / "log");
  ASSERT_NO_FATAL_FAILURE(start_long_frames(v));
  const auto sent = Clock::now();
  ASSERT_TRUE(v.signal(SIGINT));
  ASSERT_TRUE(v.signal(SIGINT));  // at once: the same request (as timeout(1) sends one twice)
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  if (!v.signal(SIGINT)) GTEST_SKIP() << "the frame ended before the second signal (a fast renderer): " << v.output();
  const int rc = v.wait(std::chrono::seconds(30));
  const double took = std::chrono::duration<double>(Clock::now() - sent).count();
  EXPECT_LT(took, 1.0) << v.output();
  // The second signal ended it, not the watchdog (half a second after the first).
  EXPECT_EQ(v.output().find("stopped by"), std::string::npos) << v.output();
  EXPECT_NE(v.output().find("meadow-view: SIGINT again: exiting now"), std::string::npos) << v.output();
  EXPECT_EQ(rc, 128 + SIGINT);
}

// Seeded sequences of presses of every binding, one a frame, with two movement keys held
// throughout: each run ends by itself (the last seed's with Esc, before its frames are up).
TEST(Responsive, RandomKeysWithMovementHeldAlwaysEnd) {
  const std::vector<std::string> keys = {"TAB", "C", "N", "F", "L", "M", "P", "K", "H", "0", "1", "2", "3",
                                         "4",   "5", "6", "7", "8", "9", "W", "A", "S", "D", "E", "R",
                                         "UP",  "DOWN", "LEFT", "RIGHT"};
  const std::vector<std::string> moves = {"W", "A", "S", "D", "E", "R", "UP", "DOWN", "LEFT", "RIGHT"};
  for (uint32_t seed : {11u, 12u, 13u}) {
    std::mt19937 rng(seed);
    std::string presses, held = moves[rng() % moves.size()] + " " + moves[rng() % moves.size()];
    for (int i = 0; i < 60; ++i) presses += keys[rng() % keys.size()] + " ";
    if (seed == 13u) presses += "ESC";
    const auto started = Clock::now();
    const Ran r = view(default_scene().string() + " --headless --size 160x90 --frames 80 --fixed-dt 0.2 --seed " +
                       std::to_string(seed) + " --press \"" + presses + "\" --hold \"" + held + "\"");
    const double took = std::chrono::duration<double>(Clock::now() - started).count();
    EXPECT_EQ(r.rc, 0) << "seed " << seed << " (presses " << presses << ", held " << held << "), after " << took
                       << " s:\n" << r.err;
    EXPECT_EQ(r.err.find("error"), std::string::npos) << "seed " << seed << ":\n" << r.err;
    std::printf("seed %u: 80 frames in %.1f s\n", seed, took);
  }
}
