// The incremental cache (cache.h).
#include "cache.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

#include "builder.h"
#include "meadow/cook/file_io.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace meadow::cook {

namespace {

uint64_t hash_file(const fs::path& p, bool& exists) {
  std::vector<uint8_t> bytes;
  std::string error;
  exists = read_file(p, bytes, error);
  return exists ? pack::hash_bytes(bytes) : 0;
}

// Its size and modification time, and (`ctime_ns`) when its inode last changed: a write, a
// rename into place or a time set by hand all set that to the time they happened.
bool stat_file(const fs::path& p, uint64_t& size, int64_t& mtime_ns, int64_t* ctime_ns = nullptr) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return false;
  size = uint64_t(st.st_size);
  mtime_ns = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  if (ctime_ns) *ctime_ns = int64_t(st.st_ctim.tv_sec) * 1000000000 + st.st_ctim.tv_nsec;
  return true;
}

// Stamps as the cache file keeps them: [path, hash, size, mtime_ns] each.
json stamps_json(const std::vector<InputStamp>& stamps) {
  json out = json::array();
  for (const InputStamp& s : stamps) out.push_back({s.path, s.hash, s.size, s.mtime_ns});
  return out;
}

std::vector<InputStamp> stamps_of(const json& j) {
  std::vector<InputStamp> out;
  for (const json& in : j) {
    InputStamp s{in.at(0).get<std::string>(), in.at(1).get<std::string>()};
    s.size = in.at(2).get<uint64_t>();
    s.mtime_ns = in.at(3).get<int64_t>();
    out.push_back(std::move(s));
  }
  return out;
}

pack::Status write_cache(const fs::path& dir, const Cache& cache, bool sync) {
  json cj = {{"cooker", cooker_version()}, {"input", cache.input}, {"settings", cache.settings},
             {"description", stamps_json(cache.description)}, {"packs", json::object()}};
  for (const auto& [name, e] : cache.packs)
    cj["packs"][name] = {{"key", e.key}, {"pack_hash", e.pack_hash}, {"inputs", stamps_json(e.inputs)}};
  const std::string text = json_text(cj, 1);
  return pack::write_file_atomic(dir / kCacheFile, {reinterpret_cast<const uint8_t*>(text.data()), text.size()},
                                 {.sync = sync});
}

// The size and time to record for a file just hashed, if they can be trusted: the file held
// still while it was hashed (`before` is its stat from just before), and its time is well in
// the past (two seconds covers filesystems that keep whole or even seconds).
void stamp(InputStamp& s, bool statted, uint64_t size_before, int64_t before) {
  uint64_t size_after = 0;
  int64_t after = 0;
  const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count();
  const bool trusted = statted && stat_file(s.path, size_after, after) && size_after == size_before &&
                       after == before && now_ns - after > 2'000'000'000;
  s.size = trusted ? size_before : 0;
  s.mtime_ns = trusted ? before : 0;
}

}  // namespace

Cache load_cache(const fs::path& dir) {
  Cache out;
  std::ifstream f(dir / kCacheFile);
  if (!f) return out;
  try {
    json j = json::parse(f);
    if (j.value("cooker", "") != cooker_version()) return out;
    out.input = j.value("input", "");
    out.settings = j.value("settings", "");
    out.description = stamps_of(j.value("description", json::array()));
    for (auto& [name, e] : j.at("packs").items())
      out.packs[name] = CacheEntry{e.at("key").get<std::string>(), e.at("pack_hash").get<std::string>(),
                                   stamps_of(e.at("inputs"))};
  } catch (const std::exception&) {
    out = Cache{};  // a damaged cache only costs a full cook
  }
  return out;
}

pack::Status update_cache(const fs::path& dir, const Cache& mine, const std::set<std::string>& owns, bool sync) {
  const fs::path lock_path = dir / ".meadow-cook-cache.lock";
  const int fd = ::open(lock_path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (fd >= 0) ::flock(fd, LOCK_EX);  // without a lock file the merge is still right when alone
  Cache merged = load_cache(dir);
  if (merged.input != mine.input || merged.settings != mine.settings) merged = Cache{};
  merged.input = mine.input;
  merged.settings = mine.settings;
  merged.description = mine.description;
  for (const std::string& name : owns) {
    if (auto it = mine.packs.find(name); it != mine.packs.end()) merged.packs[name] = it->second;
    else merged.packs.erase(name);
  }
  pack::Status status = write_cache(dir, merged, sync);
  if (fd >= 0) ::close(fd);  // closing releases the lock
  return status;
}

int64_t files_clock_now_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_REALTIME, &t);
  return int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

std::vector<InputStamp> hash_inputs(std::vector<fs::path> files, int64_t written_since_ns) {
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  std::vector<InputStamp> out;
  for (const fs::path& f : files) {
    InputStamp s{f.string(), ""};
    uint64_t size = 0;
    int64_t mtime = 0, changed = 0;
    const bool statted = stat_file(f, size, mtime, &changed);
    // (A change time later than now, read after the stat, is a clock set back since, not a
    // write during the cook.)
    if (statted && changed > written_since_ns && changed <= files_clock_now_ns()) {
      s.hash = kNotWhatWasRead;
      out.push_back(std::move(s));
      continue;
    }
    bool exists = false;
    const uint64_t h = hash_file(f, exists);
    if (exists) {
      s.hash = hex(h);
      stamp(s, statted, size, mtime);
    }
    out.push_back(std::move(s));
  }
  return out;
}

bool inputs_unchanged(std::vector<InputStamp>& inputs, bool* restamped) {
  for (InputStamp& in : inputs) {
    uint64_t size = 0;
    int64_t mtime = 0;
    const bool statted = stat_file(in.path, size, mtime);
    if (in.mtime_ns != 0 && !in.hash.empty() && statted && size == in.size && mtime == in.mtime_ns)
      continue;  // unchanged since it was hashed
    bool exists = false;
    const uint64_t now = hash_file(in.path, exists);
    if ((exists ? hex(now) : "") != in.hash) return false;
    if (exists) {
      const int64_t old = in.mtime_ns;
      stamp(in, statted, size, mtime);
      if (restamped && in.mtime_ns != old) *restamped = true;
    }
  }
  return true;
}

bool whole_pack_header(const fs::path& pack_path, pack::FileHeader& h) {
  std::ifstream f(pack_path, std::ios::binary);
  h = pack::FileHeader{};
  if (!f || !f.read(reinterpret_cast<char*>(&h), sizeof h)) return false;
  if (std::memcmp(h.magic, pack::kMagic, sizeof pack::kMagic) != 0 || h.version != pack::kFormatVersion) return false;
  std::error_code ec;
  return fs::file_size(pack_path, ec) == h.file_size && !ec;
}

bool up_to_date(CacheEntry& e, const std::string& key, const fs::path& pack_path, bool* restamped) {
  if (e.key != key) return false;
  pack::FileHeader h;
  if (!whole_pack_header(pack_path, h) || hex(h.content_hash) != e.pack_hash) return false;
  return inputs_unchanged(e.inputs, restamped);
}

bool holds(const fs::path& path, const std::vector<uint8_t>& bytes) {
  std::error_code ec;
  if (fs::file_size(path, ec) != bytes.size() || ec) return false;
  std::vector<uint8_t> now;
  std::string why;
  return read_file(path, now, why) && now == bytes;
}

PackReport current_report(const std::string& file, const CacheEntry& e, const fs::path& dir,
                          std::vector<fs::path>& inputs) {
  PackReport r;
  r.file = file;
  r.cooked = false;
  r.content_hash = std::stoull(e.pack_hash, nullptr, 16);
  std::error_code ec;
  r.bytes = fs::file_size(dir / file, ec);
  for (const auto& in : e.inputs) inputs.emplace_back(in.path);
  return r;
}

}  // namespace meadow::cook
