#include "loader.h"

#include <sys/stat.h>

#include <algorithm>

namespace meadow::view {

FileStamp FileStamp::of(const std::filesystem::path& p) {
  FileStamp s;
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) return s;
  s.exists = true;
  s.device = uint64_t(st.st_dev);
  s.inode = uint64_t(st.st_ino);
  s.size = uint64_t(st.st_size);
  s.mtime_ns = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return s;
}

Loader::Result load_pack(const std::filesystem::path& path) {
  Loader::Result r;
  r.path = path;
  r.stamp = FileStamp::of(path);
  // Payloads are checked as they are decoded below, so open() skips its own decode pass.
  pack::ReadOptions options;
  options.verify_payloads = false;
  auto opened = pack::Pack::open(path, options);
  if (!opened) {
    r.error = opened.error().describe();
    return r;
  }
  auto loaded = std::make_unique<LoadedPack>(LoadedPack{path, std::move(opened).value(), {}});
  const pack::Pack& p = loaded->pack;
  for (uint32_t i = 0; i < p.chunks().size(); ++i) {
    const pack::ChunkEntry& e = p.chunks()[i];
    if (e.kind != uint32_t(pack::ChunkKind::Vertices) && e.kind != uint32_t(pack::ChunkKind::Indices)) continue;
    std::vector<uint8_t> bytes(e.raw_size);
    if (pack::Status s = p.decode(i, bytes); !s) {
      r.error = s.error().describe();
      return r;
    }
    loaded->decoded.emplace_back(i, std::move(bytes));
    p.release(i);  // the coded bytes are not read again: their pages go back to the system
  }
  r.pack = std::move(loaded);
  return r;
}

Loader::Loader() : thread_([this] { run(); }) {}

Loader::~Loader() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Loader::enqueue_locked(const std::filesystem::path& path) {
  if (std::find(queue_.begin(), queue_.end(), path) == queue_.end()) queue_.push_back(path);
}

void Loader::request(const std::filesystem::path& path) {
  {
    std::lock_guard lock(mutex_);
    enqueue_locked(path);
  }
  wake_.notify_one();
}

// Stats every watched file (outside the lock: a stat can be slow on a busy disk) and queues
// those that changed.
void Loader::check_watched() {
  std::map<std::filesystem::path, FileStamp> watched;
  {
    std::lock_guard lock(mutex_);
    watched = watched_;
  }
  for (const auto& [path, stamp] : watched) {
    const FileStamp now = FileStamp::of(path);
    if (!now.exists || now == stamp) continue;
    std::lock_guard lock(mutex_);
    watched_[path] = now;  // queued once per change
    enqueue_locked(path);
  }
}

std::optional<Loader::Result> Loader::poll() {
  std::lock_guard lock(mutex_);
  if (done_.empty()) return std::nullopt;
  Result r = std::move(done_.front());
  done_.pop_front();
  return r;
}

bool Loader::busy() const {
  std::lock_guard lock(mutex_);
  return !queue_.empty() || in_flight_ > 0 || !done_.empty();
}

void Loader::wait(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  finished_.wait_for(lock, timeout, [&] { return stop_ || !done_.empty(); });
}

void Loader::run() {
  for (;;) {
    std::filesystem::path next;
    {
      std::unique_lock lock(mutex_);
      while (!stop_ && queue_.empty()) {
        if (wake_.wait_for(lock, std::chrono::milliseconds(50), [&] { return stop_ || !queue_.empty(); })) break;
        lock.unlock();
        check_watched();
        lock.lock();
      }
      if (stop_) return;
      next = queue_.front();
      queue_.pop_front();
      ++in_flight_;
    }
    Result r = load_pack(next);
    {
      std::lock_guard lock(mutex_);
      // Watched as read: a change after this stamp, even one made while it was read, is seen.
      watched_[next] = r.stamp;
      done_.push_back(std::move(r));
      --in_flight_;
    }
    finished_.notify_all();
  }
}

}  // namespace meadow::view
