#include "stop.h"

#include <semaphore.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>
#include <ctime>

namespace meadow::view::stop {

namespace {

constexpr int kWindow = -1;        // the reason when the window was closed
std::atomic<int> g_reason{0};      // 0 while nothing asked; else the signal, or kWindow
std::atomic<bool> g_loop_ended{false};
sem_t g_wake;                      // posted once, by the first request: wakes the watchdog
char g_partial[4096];              // the file being written (writing()), while g_has_partial
std::atomic<bool> g_has_partial{false};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free atomic");

const char* name_of(int r) {
  switch (r) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case kWindow: return "the window's closing";
    default: return "";
  }
}

// write(2) alone: safe in a signal handler, and it takes no lock a stuck thread may hold.
void say(const char* a, const char* b = "", const char* c = "") {
  char line[256];
  std::snprintf(line, sizeof line, "%s%s%s", a, b, c);
  const ssize_t n = ::write(STDERR_FILENO, line, std::strlen(line));
  (void)n;
}

// The first request for a stop; false when one came before.
bool first_request(int reason) {
  int none = 0;
  if (!g_reason.compare_exchange_strong(none, reason)) return false;
  sem_post(&g_wake);
  return true;
}

// When the first signal came (CLOCK_MONOTONIC, ns); clock_gettime is async-signal-safe.
std::atomic<int64_t> g_first_ns{0};
// One signal often arrives twice: timeout(1) sends it to the viewer and to its process group,
// a terminal's Ctrl-C goes to a wrapper's group too. Within this of the first it is the same.
constexpr int64_t kSameSignalNs = 100'000'000;

int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

void on_signal(int sig) {
  if (first_request(sig)) {
    g_first_ns.store(now_ns());
    return;
  }
  const int64_t first = g_first_ns.load();
  if (first == 0 || now_ns() - first < kSameSignalNs) return;  // the first one, again
  // A second signal: the user means it. (snprintf is not async-signal-safe; these are literals.)
  const char* msg = sig == SIGINT ? "meadow-view: SIGINT again: exiting now\n" : "meadow-view: SIGTERM again: exiting now\n";
  const ssize_t n = ::write(STDERR_FILENO, msg, std::strlen(msg));
  (void)n;
  _exit(128 + sig);
}

// Sleeps until the first request, gives the loop kGrace to end and the process to exit, then
// ends it: a frame (or a GL call waiting on one) may not end for minutes.
void watchdog() {
  while (sem_wait(&g_wake) != 0 && errno == EINTR) {
  }
  std::this_thread::sleep_for(kGrace);
  const int r = g_reason.load();
  if (g_has_partial.load()) ::unlink(g_partial);  // no half-written file left behind
  say("meadow-view: stopped by ", name_of(r),
      g_loop_ended.load() ? " while writing its output: exiting without it\n"
                          : " in the middle of a frame: exiting without finishing it\n");
  _exit(r == kWindow ? 0 : 128 + r);
}

}  // namespace

void install() {
  static std::once_flag once;
  std::call_once(once, [] {
    sem_init(&g_wake, 0, 0);
    std::thread(watchdog).detach();
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
  });
}

void request_window_close() { first_request(kWindow); }
bool requested() { return g_reason.load() != 0; }
const char* reason() { return name_of(g_reason.load()); }
void loop_ended() { g_loop_ended.store(true); }

void writing(const char* path) {
  g_has_partial.store(false);
  if (!path || std::strlen(path) >= sizeof g_partial) return;
  std::memcpy(g_partial, path, std::strlen(path) + 1);
  g_has_partial.store(true);
}

}  // namespace meadow::view::stop
