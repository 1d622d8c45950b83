// Helpers of the headless viewer tests: run the real viewer, read its PNGs, the small scene
// cooked once per test process.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "../cook/cook_fixture.h"

namespace meadow::test {

// A screenshot. An image that is missing or empty is never a quiet zero: load_png, mean and
// mean_abs_diff report it as a test failure naming the file, and a test asserts
// is_shot(img, w, h) before it compares pixels.
struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> px;
  fs::path path;  // the file it was read from, for messages
  // The pixel at (x, y); outside the image (or in an empty one) it throws, which fails the test.
  glm::ivec3 at(int x, int y) const;
  // Mean colour of a rectangle given in fractions of the image. Of an empty image or an empty
  // rectangle: a test failure, and NaN (which no comparison passes).
  glm::vec3 mean(float x0, float y0, float x1, float y1) const;
};

// Reads a PNG as RGBA. A file that is missing, unreadable or holds no pixels is a test failure
// naming it (and the Image returned is empty).
Image load_png(const fs::path& p);
// Passes when `img` was read and is w x h: ASSERT_TRUE(is_shot(img, w, h)) before comparing.
::testing::AssertionResult is_shot(const Image& img, int w, int h);
// Passes when a and b were both read and are of one size (the precondition of every comparison).
::testing::AssertionResult comparable(const Image& a, const Image& b);
// Mean absolute difference of the channels. Of images that are not comparable: a test failure,
// and NaN (so that neither "changes" nor "stays the same" can pass).
double mean_abs_diff(const Image& a, const Image& b);

struct Ran {
  int rc;
  std::string out, err;
};
// Runs meadow-view with `args`, capturing its output.
Ran view(const std::string& args);
// The shell command view() runs: meadow-view with `args`, under timeout(1), with LeakSanitizer
// off in its process (Mesa's allocations at exit; see headless_util.cpp).
std::string view_command(const std::string& args);

// meadow-view running in the background while the test goes on (to replace its packs, say),
// its stdout and stderr in `log`. Waits are on events (a line of output, the process's exit),
// each with a deadline; a viewer still running when this goes away is killed.
class Running {
 public:
  Running(const std::string& args, const fs::path& log);
  ~Running();
  Running(const Running&) = delete;
  Running& operator=(const Running&) = delete;

  bool started() const { return pid_ > 0; }
  std::string output() const;
  // Waits until the output holds `text`; false when the deadline passes or the viewer exits
  // first.
  bool wait_for_output(const std::string& text, std::chrono::seconds deadline);
  // Asks the viewer to stop (SIGTERM: it finishes the frame, writes its screenshot and exits;
  // in a frame that runs long it exits without them) and waits for it to exit: its exit status, or -1 if it had not exited by the deadline (it
  // is killed then) or was killed by a signal.
  int stop(std::chrono::seconds deadline);
  // Waits for the viewer to exit by itself: its status as stop() gives it.
  int wait(std::chrono::seconds deadline);
  // Sends `sig` to the viewer (through timeout(1), which passes it on); false once it exited.
  bool signal(int sig);

 private:
  bool exited();  // reaps the process if it has exited
  pid_t pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  fs::path log_;
};

// The small scene (24 trees and the shelter), cooked into the running test's own folder
// (ctest runs tests in parallel processes, so nothing is shared between them).
const fs::path& cooked_scene();

inline const char* kSize = " --size 320x180 ";
// From the grassy corner of the terrain towards the house, the trees and the dirt beyond.
inline const char* kCamera = " --camera 30,6,-30:0,1,0 ";

// The small scene from kCamera, two frames, after pressing `press`, written to `png`; `extra`
// adds options. The caller asserts is_shot on the result.
Image shot_after(const std::string& press, const fs::path& png, const std::string& extra = "");

}  // namespace meadow::test
