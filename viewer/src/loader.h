// Loads packs off the render thread: reads, validates and decodes each into staging memory,
// then hands it to the render thread, which uploads it within a per-frame budget.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "meadow/pack/reader.h"

namespace meadow::view {

// A pack, validated, with its coded chunks decoded (and their coded bytes released from the
// pack's memory). Raw chunks (texture mips) stay in the pack's memory and are uploaded from there.
struct LoadedPack {
  std::filesystem::path path;
  pack::Pack pack;
  // Decoded Vertices and Indices chunks, by TOC index.
  std::vector<std::pair<uint32_t, std::vector<uint8_t>>> decoded;
  const std::vector<uint8_t>* decoded_chunk(uint32_t chunk) const {
    for (const auto& [c, bytes] : decoded)
      if (c == chunk) return &bytes;
    return nullptr;
  }
};

// Identity of a file on disk, to notice when the cooker replaces it.
struct FileStamp {
  uint64_t device = 0, inode = 0, size = 0;
  int64_t mtime_ns = 0;
  bool exists = false;
  bool operator==(const FileStamp&) const = default;
  static FileStamp of(const std::filesystem::path& p);
};

class Loader {
 public:
  struct Result {
    std::filesystem::path path;
    FileStamp stamp;  // of the file that was read
    std::unique_ptr<LoadedPack> pack;  // null on error
    std::string error;                 // "what (chunk N, offset X)"
  };

  Loader();
  ~Loader();
  Loader(const Loader&) = delete;
  Loader& operator=(const Loader&) = delete;

  // Queues a pack; requests are served in order, and a pack already queued is not queued twice.
  // Every pack read (or tried) is then watched from the loader's thread, twenty times a second:
  // when its file is no longer the one last read (the cooker replaced it), it is read again,
  // with no help from the render thread, so a frame in progress does not delay the load.
  void request(const std::filesystem::path& path);
  // A finished load, if any. Never blocks.
  std::optional<Result> poll();
  // True while requests are queued or being read.
  bool busy() const;
  // Blocks until a load has finished (poll() has a result) or `timeout` has passed.
  void wait(std::chrono::milliseconds timeout) const;

 private:
  void run();
  void check_watched();
  mutable std::mutex mutex_;
  void enqueue_locked(const std::filesystem::path& path);  // once; mutex_ held
  std::map<std::filesystem::path, FileStamp> watched_;  // pack -> the file last read
  std::condition_variable wake_;
  mutable std::condition_variable finished_;
  std::deque<std::filesystem::path> queue_;
  std::deque<Result> done_;
  int in_flight_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

// Reads one pack as the loader thread does (exposed for tests).
Loader::Result load_pack(const std::filesystem::path& path);

}  // namespace meadow::view
