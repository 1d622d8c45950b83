// meadow-cook killed at any moment: every pack is the old whole pack or the new one, and what a
// killed cook left behind is cleaned up by the next, without touching a live cook's files.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "cook_fixture.h"
#include "meadow/pack/reader.h"

using namespace meadow;
using namespace meadow::test;
using cook::CookResult;

namespace {

const char* kPacks[] = {"static.mpk", "trees.mpk", "balloon.mpk", "scene.mpk"};

std::vector<fs::path> temporaries(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path());
  return found;
}

// Every pack of the scene changes: a moved tree, a brighter light, a recoloured balloon and a
// new static material colour.
void change_everything(const fs::path& dir) {
  const fs::path scene = dir / "scene.json";
  nlohmann::json j;
  {
    std::ifstream f(scene);
    j = nlohmann::json::parse(f);
  }
  j["groups"]["trees"]["instances"][0]["position"][0] = j["groups"]["trees"]["instances"][0]["position"][0].get<double>() + 2;
  j["lights"][1]["intensity"] = 9;
  std::ofstream(scene) << j.dump(2);
  write_text(dir / "balloon.mtl", "newmtl Fabric\nKd 0.2 0.3 0.9\n");
  std::string mtl;
  {
    std::ifstream f(dir / "static.mtl");
    mtl.assign(std::istreambuf_iterator<char>(f), {});
  }
  const size_t at = mtl.find("Kd 0.3 0.6 0.2");
  ASSERT_NE(at, std::string::npos);
  mtl.replace(at, 14, "Kd 0.5 0.6 0.2");
  write_text(dir / "static.mtl", mtl);
}

// meadow-cook SCENE -o OUT in a child process; returns its pid.
pid_t start_cook(const fs::path& scene, const fs::path& out) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(MEADOW_COOK_EXE, MEADOW_COOK_EXE, scene.c_str(), "-o", out.c_str(), "--jobs", "2", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

}  // namespace

TEST(CrashSafeCook, ACookKilledAtAnyMomentLeavesEachPackOldOrNewAndTheNextCookCleansUp) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  const fs::path scene = write_small_scene(d / "src", 24);
  ASSERT_EQ(cook_dir(scene, d / "old").status, CookResult::Status::Ok);
  std::map<std::string, std::vector<uint8_t>> old_packs, new_packs;
  for (const char* f : kPacks) old_packs[f] = read_bytes(d / "old" / f);
  change_everything(d / "src");
  ASSERT_EQ(cook_dir(scene, d / "new").status, CookResult::Status::Ok);
  for (const char* f : kPacks) {
    new_packs[f] = read_bytes(d / "new" / f);
    ASSERT_NE(new_packs[f], old_packs[f]) << f << " must change for the test to mean anything";
  }

  // How long a cook from the old packs to the new takes, to spread the kills over it: the
  // fastest of three (a slow one, on a loaded machine, would put kills after the cook's end),
  // timed from the start of the process alone.
  int status = 0;
  long cook_us = std::numeric_limits<long>::max();
  for (int i = 0; i < 3; ++i) {
    const fs::path timed_out = d / ("timed" + std::to_string(i));
    fs::copy(d / "old", timed_out, fs::copy_options::recursive);
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t timed = start_cook(scene, timed_out);
    ASSERT_GT(timed, 0);
    ASSERT_EQ(::waitpid(timed, &status, 0), timed);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    cook_us = std::min<long>(cook_us, long(std::chrono::duration_cast<std::chrono::microseconds>(
                                                std::chrono::steady_clock::now() - t0).count()));
  }

  // Kills at random moments within that time. The machine's load changes while the test runs:
  // a kill that comes after the cook has ended narrows the window for the next ones, and the
  // rounds go on until enough kills have landed mid-cook (each round's checks hold either way).
  std::mt19937 rng(1234);  // fixed: a failure can be run again as it was
  constexpr int kWantedMidCook = 10, kMaxRounds = 40;
  long window_us = cook_us;
  int killed_mid_cook = 0, left_temporaries = 0;
  for (int round = 0; round < kMaxRounds && killed_mid_cook < kWantedMidCook; ++round) {
    const fs::path out = d / ("round" + std::to_string(round));
    fs::copy(d / "old", out, fs::copy_options::recursive);
    const pid_t pid = start_cook(scene, out);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<long>(0, window_us)(rng)));
    ::kill(pid, SIGKILL);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    killed_mid_cook += WIFSIGNALED(status);
    // (Never below a third of the cook: kills that all land in its start-up would test nothing.)
    if (!WIFSIGNALED(status)) window_us = std::max(window_us * 7 / 10, cook_us / 3);
    for (const char* f : kPacks) {
      const std::vector<uint8_t> now = read_bytes(out / f);
      EXPECT_TRUE(now == old_packs[f] || now == new_packs[f]) << "round " << round << ": " << f
                                                              << " is neither the old pack nor the new one";
      auto opened = pack::Pack::open(out / f);
      EXPECT_TRUE(opened.ok()) << "round " << round << ": " << f << ": " << opened.error().describe();
    }
    left_temporaries += int(!temporaries(out).empty());
    // The next cook finishes the job, and removes what the killed one left.
    CookResult next = cook_dir(scene, out);
    ASSERT_EQ(next.status, CookResult::Status::Ok) << diags_text(next);
    for (const char* f : kPacks) EXPECT_EQ(read_bytes(out / f), new_packs[f]) << "round " << round << ": " << f;
    const std::vector<fs::path> left = temporaries(out);
    EXPECT_TRUE(left.empty()) << "round " << round << ": " << (left.empty() ? fs::path() : left.front());
  }
  EXPECT_GE(killed_mid_cook, kWantedMidCook) << "kills must land while the cook runs";
  RecordProperty("kills_that_left_temporaries", left_temporaries);
}

TEST(CrashSafeCook, StaleTemporariesAreRemovedAndThoseOfALiveCookAreKept) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  const fs::path scene = write_small_scene(d / "src", 6);
  const fs::path out = d / "out";
  ASSERT_EQ(cook_dir(scene, out).status, CookResult::Status::Ok);
  // A killed cook's temporary (nobody holds it), and a live cook's (held, as write_file_atomic
  // holds its own, by a lock on an open file).
  const fs::path stale = out / ".static.mpk.tmp-AbC123", live = out / ".trees.mpk.tmp-XyZ789";
  write_text(stale, std::string(1 << 20, 'x'));
  write_text(live, "being written");
  const int held = ::open(live.c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
  const fs::path not_ours = out / "notes.tmp-123456";  // not a temporary's name: left alone
  write_text(not_ours, "mine");

  CookResult r = cook_dir(scene, out);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  EXPECT_EQ(r.stale_temporaries_removed, 1u);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live)) << "a live cook's temporary must survive another cook";
  EXPECT_TRUE(fs::exists(not_ours));
  ::close(held);
  // Once its writer is gone, the next cook removes it.
  CookResult again = cook_dir(scene, out);
  ASSERT_EQ(again.status, CookResult::Status::Ok);
  EXPECT_EQ(again.stale_temporaries_removed, 1u);
  EXPECT_FALSE(fs::exists(live));
}
