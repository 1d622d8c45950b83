// Encoded textures kept between cooks, addressed by what they were cooked from: the bytes of
// the source images and every setting that shapes the blocks. A pack cooked again because some
// other input of it changed (a moved tree re-cooks trees.mpk and scene.mpk) reads its
// unchanged textures back instead of decoding, filtering and block-compressing them again,
// which is most of those packs' cook time.
//
// One folder per pack (OUT/.meadow-cook-cache.d/<pack>), owned by that pack's cook, so the
// per-pack build steps that run side by side never touch each other's entries (two cooks of the
// same pack take turns: see the constructor). Entries are
// written atomically and carry a checksum: an entry that does not read back whole is a miss,
// never a wrong texture.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "meadow/cook/diagnostics.h"
#include "meadow/cook/texture.h"

namespace meadow::cook {

// Builds a cache key: feed it everything that decides the cooked texture.
class TextureKey {
 public:
  TextureKey& add(std::string_view text);
  TextureKey& add(double value);
  // An image: its bytes (read_image's, or those embedded in a model) and its name. False when
  // it has no bytes (missing, or unreadable): such a texture is not cached.
  bool add_image(const TextureRef& ref);
  uint64_t value() const;

 private:
  std::vector<uint8_t> bytes_;
};

// `ref` with its file's bytes read into `embedded` (its path kept for names and messages), so
// that the bytes a key hashes are the bytes then decoded, even if the file changes meanwhile.
// Unreadable: returned as it was, and decode_image reports why.
TextureRef read_image(const TextureRef& ref);

// What a cached texture brings back besides its blocks.
struct CachedTexture {
  CookedTexture texture;
  bool inferred_cutout = false;  // the cooker decided cutout from the texture's alpha
  std::vector<Diagnostic> warnings;  // what decoding it said, repeated on every cook
};

class TextureCache {
 public:
  TextureCache() = default;  // disabled: finds nothing, keeps nothing
  // `read` false (meadow-cook --force): every texture is cooked again, and kept for next time.
  // Holds an exclusive lock on the folder until destroyed (another cook of the same pack waits).
  TextureCache(std::filesystem::path dir, bool read);
  ~TextureCache();
  TextureCache(const TextureCache&) = delete;
  TextureCache& operator=(const TextureCache&) = delete;

  bool enabled() const { return !dir_.empty(); }

  // Thread-safe. False on a miss, or when the entry is damaged (it is then cooked again).
  bool find(uint64_t key, CachedTexture& out);
  // Thread-safe. Best effort: a failed write only costs the next cook an encode.
  void store(uint64_t key, const CookedTexture& texture, bool inferred_cutout,
             const std::vector<Diagnostic>& warnings);
  // The one way a cook goes through the cache (materials and sky faces alike). With `key`
  // (a complete key; none when an image could not be read), a hit fills `out` (marked cached)
  // and replays its cook's warnings into `diags`. Otherwise `make` cooks into `out` and
  // `diags` and says whether it made a texture; one made under a key is stored with the
  // warnings it gave (`diags` must be this texture's alone: all of it is stored). Returns
  // whether `out` holds a texture.
  bool find_or_cook(std::optional<uint64_t> key, CachedTexture& out, Diagnostics& diags,
                    const std::function<bool()>& make);
  // Removes the entries (and stray temporary files) this cook neither found nor stored: the
  // folder holds what the pack's last cook used, no more.
  void prune();

 private:
  std::filesystem::path path_of(uint64_t key) const;

  std::filesystem::path dir_;
  bool read_ = true;
  int lock_fd_ = -1;
  std::mutex mutex_;
  std::set<std::string> used_;
};

// The folder that holds every pack's cached textures (OUT/.meadow-cook-cache.d), and the one of
// `pack` ("trees.mpk" -> OUT/.meadow-cook-cache.d/trees).
std::filesystem::path texture_cache_root(const std::filesystem::path& out_dir);
std::filesystem::path texture_cache_dir(const std::filesystem::path& out_dir, const std::string& pack);

}  // namespace meadow::cook
