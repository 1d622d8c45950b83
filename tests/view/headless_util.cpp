#include "headless_util.h"

#include <gtest/gtest.h>
#include <stb_image.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <thread>
#include <sstream>

namespace meadow::test {

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
std::string name_of(const Image& img) { return img.path.empty() ? std::string("an image") : img.path.string(); }
}  // namespace

glm::ivec3 Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= w || y >= h || px.size() != size_t(w) * size_t(h) * 4)
    throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") outside " + name_of(*this) +
                            " (" + std::to_string(w) + "x" + std::to_string(h) + ")");
  const uint8_t* p = &px[(size_t(y) * w + x) * 4];
  return {p[0], p[1], p[2]};
}

glm::vec3 Image::mean(float x0, float y0, float x1, float y1) const {
  if (px.empty()) {
    ADD_FAILURE() << "the mean of " << name_of(*this) << ", which is empty (missing or unreadable)";
    return glm::vec3(kNaN);
  }
  glm::vec3 s(0);
  int n = 0;
  for (int y = int(y0 * h); y < int(y1 * h); ++y)
    for (int x = int(x0 * w); x < int(x1 * w); ++x) {
      s += glm::vec3(at(x, y));
      ++n;
    }
  if (n == 0) {
    ADD_FAILURE() << "the mean of an empty rectangle (" << x0 << ", " << y0 << ")-(" << x1 << ", " << y1 << ") of "
                  << name_of(*this);
    return glm::vec3(kNaN);
  }
  return s / float(n);
}

Image load_png(const fs::path& p) {
  Image img;
  img.path = p;
  int comp = 0, w = 0, h = 0;
  stbi_uc* d = stbi_load(p.c_str(), &w, &h, &comp, 4);
  if (!d) {
    ADD_FAILURE() << "no screenshot " << p << ": " << (fs::exists(p) ? stbi_failure_reason() : "no such file");
    return img;
  }
  if (w > 0 && h > 0) {
    img.w = w;
    img.h = h;
    img.px.assign(d, d + size_t(w) * size_t(h) * 4);
  } else {
    ADD_FAILURE() << "the screenshot " << p << " holds no pixels";
  }
  stbi_image_free(d);
  return img;
}

::testing::AssertionResult is_shot(const Image& img, int w, int h) {
  if (img.px.empty()) return ::testing::AssertionFailure() << "no screenshot: " << name_of(img) << " is missing or empty";
  if (img.w != w || img.h != h || img.px.size() != size_t(w) * size_t(h) * 4)
    return ::testing::AssertionFailure() << name_of(img) << " is " << img.w << "x" << img.h << ", not " << w << "x" << h;
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult comparable(const Image& a, const Image& b) {
  if (a.px.empty() || b.px.empty())
    return ::testing::AssertionFailure() << "comparing " << name_of(a) << " with " << name_of(b) << ": "
                                         << name_of(a.px.empty() ? a : b) << " is missing or empty";
  if (a.w != b.w || a.h != b.h || a.px.size() != b.px.size())
    return ::testing::AssertionFailure() << name_of(a) << " is " << a.w << "x" << a.h << " and " << name_of(b) << " "
                                         << b.w << "x" << b.h << ": not comparable";
  return ::testing::AssertionSuccess();
}

double mean_abs_diff(const Image& a, const Image& b) {
  if (auto ok = comparable(a, b); !ok) {
    ADD_FAILURE() << ok.message();
    return std::numeric_limits<double>::quiet_NaN();
  }
  double s = 0;
  for (size_t i = 0; i < a.px.size(); ++i) s += std::abs(int(a.px[i]) - int(b.px[i]));
  return s / double(a.px.size());
}

// The shell command that runs meadow-view with `args`, under timeout(1) as a last resort.
std::string view_command(const std::string& args) {
  // Under the asan preset, Mesa's EGL and llvmpipe leave a few small allocations at exit that
  // LeakSanitizer reports without a usable stack (the driver has no frame pointers): leaks are
  // not checked in the viewer's process; ASan's other checks stay on.
  const char* asan = std::getenv("ASAN_OPTIONS");
  return std::string("env ASAN_OPTIONS='") + (asan ? asan : "") + ":detect_leaks=0' timeout 300 " +
         std::string(MEADOW_VIEW_EXE) + " " + args;
}

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

Ran view(const std::string& args) {
  const fs::path d = test_dir();
  fs::create_directories(d);
  const std::string cmd = view_command(args) + " >" + (d / "out").string() + " 2>" + (d / "err").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(d / "out"), slurp(d / "err")};
}

Running::Running(const std::string& args, const fs::path& log) : log_(log) {
  fs::create_directories(log.parent_path());
  const std::string cmd = "exec " + view_command(args) + " >" + log.string() + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  // A process group of its own (timeout's and the viewer's), so that the destructor can kill
  // both.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  const int e = posix_spawn(&pid, "/bin/sh", nullptr, &attr, const_cast<char* const*>(argv), environ);
  posix_spawnattr_destroy(&attr);
  if (e != 0) {
    ADD_FAILURE() << "cannot start meadow-view: " << std::strerror(e);
    return;
  }
  pid_ = pid;
}

Running::~Running() {
  if (pid_ <= 0 || exited()) return;
  ::kill(-pid_, SIGKILL);
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, &status_, 0);
}

bool Running::exited() {
  if (reaped_) return true;
  if (pid_ <= 0) return true;
  if (::waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
  return reaped_;
}

std::string Running::output() const { return slurp(log_); }

bool Running::wait_for_output(const std::string& text, std::chrono::seconds deadline) {
  const auto until = std::chrono::steady_clock::now() + deadline;
  for (;;) {
    // Once more after an exit: the line may have come just before it.
    const bool gone = exited();
    if (output().find(text) != std::string::npos) return true;
    if (gone || std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a poll, not a wait for time to pass
  }
}

bool Running::signal(int sig) {
  if (pid_ <= 0 || exited()) return false;
  // To the viewer itself, timeout(1)'s child: timeout passes the first signal on and then
  // ignores that signal (it sends it to its process group too), so a second would not arrive.
  std::ifstream children("/proc/" + std::to_string(pid_) + "/task/" + std::to_string(pid_) + "/children");
  pid_t viewer = 0;
  if (!(children >> viewer) || viewer <= 0) return false;
  return ::kill(viewer, sig) == 0;
}

int Running::stop(std::chrono::seconds deadline) {
  if (pid_ <= 0) return -1;
  if (!exited()) ::kill(pid_, SIGTERM);  // timeout(1) passes it on to the viewer
  return wait(deadline);
}

int Running::wait(std::chrono::seconds deadline) {
  if (pid_ <= 0) return -1;
  const auto until = std::chrono::steady_clock::now() + deadline;
  while (!exited()) {
    if (std::chrono::steady_clock::now() > until) {
      ::kill(-pid_, SIGKILL);
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status_, 0);
      reaped_ = true;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
}

const fs::path& cooked_scene() {
  static const fs::path out = [] {
    const fs::path root = test_dir() / "scene";
    fs::remove_all(root);
    const fs::path scene = write_small_scene(root / "src", 24, true);
    auto r = cook_dir(scene, root / "packs");
    EXPECT_EQ(r.status, meadow::cook::CookResult::Status::Ok) << diags_text(r);
    return root / "packs";
  }();
  return out;
}


Image shot_after(const std::string& press, const fs::path& png, const std::string& extra) {
  fs::remove(png);  // a picture left by an earlier run is not this one
  Ran r = view(cooked_scene().string() + " --headless --frames 2" + kSize + kCamera + extra + " --press \"" + press +
               "\" --screenshot " + png.string());
  EXPECT_EQ(r.rc, 0) << r.err;
  return load_png(png);
}

}  // namespace meadow::test
