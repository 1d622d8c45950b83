// The incremental cache: OUT/.meadow-cook-cache.json records, for every pack, the key it was
// cooked with, its content hash and a stamp of every file it read; a pack whose key, file and
// inputs are unchanged is not cooked again.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "meadow/cook/cook.h"
#include "meadow/pack/format.h"
#include "meadow/pack/writer.h"

namespace meadow::cook {

inline constexpr const char* kCacheFile = ".meadow-cook-cache.json";

// An input as the cache last saw it: its content hash ("" if it was missing, kNotWhatWasRead if
// it was written while its pack cooked), and its size and modification time. A file whose size
// and time are unchanged is taken as unchanged, as make and git do; any other file is hashed
// again, so a touched but identical file costs a hash and no cook. A time too close to the
// moment it was hashed is not trusted (mtime_ns 0): a write in the same clock tick would not
// change it.
struct InputStamp {
  std::string path, hash;
  uint64_t size = 0;
  int64_t mtime_ns = 0;
};

struct CacheEntry {
  std::string key;
  std::string pack_hash;
  std::vector<InputStamp> inputs;
};

// The cache file: what every pack was cooked from, and for which input and settings.
struct Cache {
  std::map<std::string, CacheEntry> packs;
  std::string input;     // the scene description or model, absolute
  std::string settings;  // settings_key() of that cook
  // The scene description's own stamp. It is no pack's input: each pack's key covers the part
  // of it that the pack reads, so a moved tree leaves static.mpk up to date. An unchanged
  // description lets a cook with nothing to do finish without parsing it.
  std::vector<InputStamp> description;
};

// The cache of `dir`; empty when there is none, it is damaged or of another cooker.
Cache load_cache(const std::filesystem::path& dir);

// Writes the cache merged with the one on disk now, under an exclusive lock: the entries of
// the packs this cook `owns` are replaced (or dropped, when it has none for them), the others'
// are kept. So cooks of different packs of one folder side by side (`--only`, as Ninja runs
// them) do not undo each other. A cache of another input or settings is replaced whole.
pack::Status update_cache(const std::filesystem::path& dir, const Cache& mine, const std::set<std::string>& owns,
                          bool sync);

// Now, on the clock files' times are on (real time, in ns). A file whose inode changes (a write,
// a rename into place, its times set) after now gets a later change time, unless the kernel
// stamps with its coarse clock and the change comes within a tick (a few milliseconds) of now,
// or the filesystem keeps coarse times (FAT: 2 s) or another machine's clock (a network share).
int64_t files_clock_now_ns();

// What a stamp's hash is when the file may not hold what the cook read: no file's hash is this,
// so the next cook cooks its pack again.
inline constexpr const char* kNotWhatWasRead = "written during the cook";

// Stamps of `files` (sorted, once each). A file whose inode changed after `written_since_ns` (the
// cook's start, files_clock_now_ns) was written while the cook ran, maybe after the cook read
// it: its stamp gets kNotWhatWasRead, not the hash of bytes the pack may not hold. The change
// time, not the modification time, decides: a copy that keeps its source's times (cp -p,
// rsync -a, tar) or a time set into the future says nothing of when the file was written.
std::vector<InputStamp> hash_inputs(std::vector<std::filesystem::path> files,
                                    int64_t written_since_ns = INT64_MAX);

// Whether every recorded input still has the content it was hashed with. An input hashed
// again and found unchanged gets a fresh stamp (and `*restamped` is set).
bool inputs_unchanged(std::vector<InputStamp>& inputs, bool* restamped);

// The header of a pack on disk that is whole: a pack of this format whose file is as long as
// its header says (one cut short by a crash before an unsynced write reached the disk is not).
bool whole_pack_header(const std::filesystem::path& pack_path, pack::FileHeader& h);

// Whether the pack recorded by `e` is on disk and was cooked with `key` from inputs that did
// not change (see inputs_unchanged for `restamped`).
bool up_to_date(CacheEntry& e, const std::string& key, const std::filesystem::path& pack_path,
                bool* restamped = nullptr);

// Whether `path` already holds exactly `bytes`, so that writing them would change nothing
// but the file's identity (and make an open viewer reload it).
bool holds(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);

// The report of a pack the cache found current; its inputs go to `inputs` (for the depfile).
PackReport current_report(const std::string& file, const CacheEntry& e, const std::filesystem::path& dir,
                          std::vector<std::filesystem::path>& inputs);

}  // namespace meadow::cook
