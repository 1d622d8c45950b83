#include "stop.h"

#include <semaphore.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <mutex>
#include <thread>

namespace meadow::view::stop {

namespace {

constexpr int kWindow = -1;     // the reason when the window was closed
std::atomic<int> g_reason{0};   // 0 while nothing asked; else the signal, or kWindow
std::atomic<int64_t> g_asked_ns{0}, g_loop_ended_ns{0};  // CLOCK_MONOTONIC; 0: not yet
std::atomic<int> g_exit_code{-1};                        // set by finished(); -1: not yet
sem_t g_wake;                   // posted once, by the first request: wakes the watchdog
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<int64_t>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

// The file being written (writing()): two slots, so that a reader (the watchdog, or the handler
// of a second signal) always finds a whole path in the published one while the next is copied.
char g_partial[2][4096];
std::atomic<int> g_partial_slot{-1};  // the slot holding the path; -1: none

// One signal often arrives twice: timeout(1) sends it to the viewer and to its process group,
// a terminal's Ctrl-C goes to a wrapper's group too. Within this of the first it is the same.
constexpr int64_t kSameSignalNs = 100'000'000;

int64_t now_ns() {  // clock_gettime is async-signal-safe
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

const char* name_of(int r) {
  switch (r) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case kWindow: return "the window's closing";
    default: return "";
  }
}

// write(2) alone: safe in a signal handler, and it takes no lock a stuck thread may hold.
void say(const char* text) {
  const ssize_t n = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)n;
}

void remove_partial() {  // async-signal-safe
  const int slot = g_partial_slot.load();
  if (slot >= 0) ::unlink(g_partial[slot]);
}

// The first request for a stop; false when one came before.
bool first_request(int reason) {
  int none = 0;
  if (!g_reason.compare_exchange_strong(none, reason)) return false;
  g_asked_ns.store(now_ns());
  sem_post(&g_wake);
  return true;
}

void on_signal(int sig) {
  if (first_request(sig)) return;
  const int64_t asked = g_asked_ns.load();
  if (asked == 0 || now_ns() - asked < kSameSignalNs) return;  // the first one, again
  // A second signal: the user means it.
  remove_partial();
  say(sig == SIGINT ? "meadow-view: SIGINT again: exiting now\n" : "meadow-view: SIGTERM again: exiting now\n");
  _exit(128 + sig);
}

void sleep_until(int64_t ns) {
  const int64_t left = ns - now_ns();
  if (left > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(left));
}

// Sleeps until the first request, then gives the frame under way kGrace from it to end, and the
// outputs kGrace from the loop's end to be written. A viewer that has written them and is only
// tearing down is ended with its own exit code; one still in a frame or its outputs is ended as
// 128 + the signal (0 for a closed window), its partial file removed: a frame (or a GL call
// waiting on one) may not end for minutes.
void watchdog() {
  while (sem_wait(&g_wake) != 0 && errno == EINTR) {
  }
  const int64_t grace = std::chrono::nanoseconds(kGrace).count();
  sleep_until(g_asked_ns.load() + grace);
  if (const int64_t ended = g_loop_ended_ns.load(); ended != 0 && g_exit_code.load() < 0) sleep_until(ended + grace);
  if (const int code = g_exit_code.load(); code >= 0) _exit(code);  // done; teardown ran long
  const int r = g_reason.load();
  remove_partial();
  char line[256];
  std::snprintf(line, sizeof line, "meadow-view: stopped by %s %s\n", name_of(r),
                g_loop_ended_ns.load() != 0 ? "while writing its output: exiting without it"
                                            : "in the middle of a frame: exiting without finishing it");
  say(line);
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
bool signalled() { return g_reason.load() > 0; }
void loop_ended() { g_loop_ended_ns.store(now_ns()); }
void finished(int exit_code) { g_exit_code.store(exit_code < 0 ? 1 : exit_code); }

void writing(const char* path) {
  if (!path || std::strlen(path) >= sizeof g_partial[0]) {
    g_partial_slot.store(-1);
    return;
  }
  const int next = g_partial_slot.load() == 0 ? 1 : 0;
  std::memcpy(g_partial[next], path, std::strlen(path) + 1);
  g_partial_slot.store(next);
}

}  // namespace meadow::view::stop
