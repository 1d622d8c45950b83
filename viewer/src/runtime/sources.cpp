#include "runtime/sources.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>

#include "meadow/pack/writer.h"  // hash_bytes

extern char** environ;

namespace meadow::view {

namespace fs = std::filesystem;

namespace {
std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}
}  // namespace

bool is_source(const fs::path& p) {
  const std::string e = lower_extension(p);
  return e == ".obj" || e == ".gltf" || e == ".glb" || e == ".json";
}

std::optional<OpenTarget> open_target(const fs::path& p, const fs::path& cache_root) {
  std::error_code ec;
  OpenTarget t;
  t.path = p;
  if (fs::is_directory(p, ec)) {
    // A folder of packs, or an export folder with a scene.json but no packs yet.
    if (fs::exists(p / pack::pack_file_name(pack::PackKind::Scene), ec) || !fs::exists(p / "scene.json", ec)) {
      t.packs = p;
      return t;
    }
    t.path = p / "scene.json";
  } else if (lower_extension(p) == ".mpk") {
    t.packs = p;
    return t;
  }
  if (!is_source(t.path) || !fs::is_regular_file(t.path, ec)) return std::nullopt;
  t.cook = true;
  t.packs = cache_folder(t.path, cache_root);
  return t;
}

std::optional<OpenTarget> dropped_target(const std::vector<std::string>& paths, const fs::path& cache_root) {
  for (const std::string& p : paths)
    if (auto t = open_target(p, cache_root)) return t;
  return std::nullopt;
}

fs::path default_cache_root() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return fs::path(x) / "meadow";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "meadow";
  return fs::temp_directory_path() / "meadow-cache";
}

fs::path cache_folder(const fs::path& source, const fs::path& cache_root) {
  const fs::path absolute = fs::absolute(source).lexically_normal();
  const std::string abs = absolute.string();
  const uint64_t h = pack::hash_bytes({reinterpret_cast<const uint8_t*>(abs.data()), abs.size()});
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  // A scene description is named after its folder (every one is called scene.json).
  const std::string stem = lower_extension(absolute) == ".json" ? absolute.parent_path().filename().string()
                                                                 : absolute.stem().string();
  return cache_root / (stem + "-" + std::string(hex, 12));
}

fs::path find_cooker() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / "meadow-cook";
    if (::access(beside.c_str(), X_OK) == 0) return beside;
  }
  return "meadow-cook";  // posix_spawnp looks it up on PATH
}

CookRun run_cooker(const fs::path& cooker, const fs::path& source, const fs::path& out_dir) {
  CookRun run;
  int pipe_fds[2];
  // Close-on-exec: no other child inherits the write end (the dup2 onto 1 and 2 clears it).
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    run.output = std::string("cannot start meadow-cook: ") + std::strerror(errno);
    return run;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  const std::string c = cooker.string(), s = source.string(), o = out_dir.string();
  // Not quiet: the report lines ("cooked", "up to date") say what was done.
  const char* argv[] = {c.c_str(), s.c_str(), "-o", o.c_str(), nullptr};
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, c.c_str(), &actions, nullptr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (err != 0) {
    ::close(pipe_fds[0]);
    run.output = "cannot start " + c + ": " + std::strerror(err);
    return run;
  }
  char buf[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    run.output.append(buf, size_t(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  // Every line of a cooked pack starts "cooked" (or "unchanged": cooked to the same bytes).
  for (size_t at = 0; at < run.output.size();) {
    const size_t end = std::min(run.output.find('\n', at), run.output.size());
    const std::string_view line(run.output.data() + at, end - at);
    if (line.rfind("cooked ", 0) == 0 || line.rfind("unchanged ", 0) == 0) run.cooked = true;
    at = end + 1;
  }
  return run;
}

}  // namespace meadow::view
