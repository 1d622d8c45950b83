// The viewer while its packs change under it: a pack cut short in place (as `cp` over an open
// pack leaves it for a moment) is refused by name and the viewer keeps drawing what it had,
// then picks up the whole pack when it is back. Each step waits on the viewer's own output.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>

#include "headless_util.h"

using namespace meadow;
using namespace meadow::test;

namespace {

// meadow-view in the background, its stdout and stderr read through one pipe.
class Viewer {
 public:
  explicit Viewer(const std::vector<std::string>& args) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::dup2(fds[1], 2);
      std::vector<char*> argv;
      std::string exe = MEADOW_VIEW_EXE;
      argv.push_back(exe.data());
      std::vector<std::string> copy = args;
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      // Mesa's own allocations look like leaks to LeakSanitizer (as in every headless test).
      const char* asan = std::getenv("ASAN_OPTIONS");
      ::setenv("ASAN_OPTIONS", (std::string(asan ? asan : "") + ":detect_leaks=0").c_str(), 1);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    fd_ = fds[0];
  }
  ~Viewer() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) ::close(fd_);
  }
  bool started() const { return pid_ > 0 && fd_ >= 0; }

  // Reads output until `text` appears after `from` (an offset into output()), the viewer exits,
  // or `limit` passes. Generous limits: the machine may be loaded; nothing here sleeps blindly.
  bool wait_for(const std::string& text, size_t from = 0, std::chrono::seconds limit = std::chrono::seconds(120)) {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (out_.find(text, from) == std::string::npos) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, int(std::min<long>(left.count(), 1000))) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) return out_.find(text, from) != std::string::npos;  // exited
      out_.append(buf, size_t(n));
    }
    return true;
  }
  bool running() {
    if (exited_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
    }
    return !exited_;
  }
  // SIGTERM, then the exit status (as waitpid gives it).
  int stop() {
    if (!exited_) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, &status_, 0);
      exited_ = true;
    }
    wait_for("\x01", 0, std::chrono::seconds(1));  // the rest of the output
    return status_;
  }
  const std::string& output() const { return out_; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string out_;
  bool exited_ = false;
  int status_ = 0;
};

// Writes `bytes` into `path` in place (same inode), as cp does: truncate, then write.
void write_in_place(const fs::path& path, const std::vector<uint8_t>& bytes, size_t count) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC);
  ASSERT_GE(fd, 0) << path;
  ASSERT_EQ(::write(fd, bytes.data(), count), ssize_t(count));
  ::close(fd);
}

}  // namespace

TEST(HeadlessView, APackCutShortUnderTheViewerIsNamedAndTheWholePackIsPickedUpWhenItIsBack) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  const fs::path scene = write_small_scene(d / "src", 6);
  ASSERT_EQ(cook_dir(scene, d / "packs").status, meadow::cook::CookResult::Status::Ok);
  // The pack that will come back: the same scene with red grass, cooked elsewhere.
  std::string mtl;
  {
    std::ifstream f(d / "src/static.mtl");
    mtl.assign(std::istreambuf_iterator<char>(f), {});
  }
  const std::string grass = "map_Kd textures\\grass.png", green = "Kd 0.3 0.6 0.2";
  ASSERT_NE(mtl.find(grass), std::string::npos);
  ASSERT_NE(mtl.find(green), std::string::npos);
  mtl.replace(mtl.find(grass), grass.size(), "");
  mtl.replace(mtl.find(green), green.size(), "Kd 0.9 0.05 0.05");
  write_text(d / "src/static.mtl", mtl);
  ASSERT_EQ(cook_dir(scene, d / "red").status, meadow::cook::CookResult::Status::Ok);
  const std::vector<uint8_t> red = read_bytes(d / "red/static.mpk");
  ASSERT_GT(red.size(), 1000u);

  const fs::path pack = d / "packs/static.mpk", shot = d / "after.png";
  Viewer v({(d / "packs").string(), "--headless", "--size", "96x54", "--frames", "1000000", "--camera", "0,10,-20:0,0,-21",
            "--screenshot", shot.string()});
  ASSERT_TRUE(v.started());
  ASSERT_TRUE(v.wait_for("meadow-view: loaded")) << v.output();

  // Cut short in place: the viewer names the pack, says it keeps what it had, and goes on.
  size_t mark = v.output().size();
  write_in_place(pack, red, red.size() / 3);
  ASSERT_TRUE(v.wait_for("static.mpk: error:", mark)) << v.output();
  EXPECT_TRUE(v.wait_for("keeping the pack loaded before", mark)) << v.output();
  EXPECT_TRUE(v.running()) << "the viewer died: " << v.output();

  // The whole pack again, in place: it is picked up.
  mark = v.output().size();
  write_in_place(pack, red, red.size());
  ASSERT_TRUE(v.wait_for("meadow-view: reloaded static.mpk", mark)) << v.output();
  const int status = v.stop();
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0) << ": " << v.output();
  EXPECT_EQ(WEXITSTATUS(status), 0) << v.output();
  const Image img = load_png(shot);
  ASSERT_FALSE(img.px.empty()) << "no screenshot: " << v.output();
  const glm::vec3 c = img.mean(0.2f, 0.6f, 0.8f, 1.0f);
  EXPECT_GT(c.r, c.g * 2) << "the grass of the pack that came back is red: " << c.r << "," << c.g << "," << c.b;
}
