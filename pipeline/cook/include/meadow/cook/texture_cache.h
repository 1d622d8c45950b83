// Encoded textures kept between cooks, addressed by what they were cooked from: the bytes of
// the source images and every setting that shapes the blocks. A pack cooked again because some
// other input of it changed (a moved tree re-cooks trees.mpk and scene.mpk) reads its
// unchanged textures back instead of decoding, filtering and block-compressing them again,
// which is most of those packs' cook time.
//
// One folder per pack (OUT/.meadow-cook-cache.d/<pack>), owned by that pack's cook, so the
// per-pack build steps that run side by side never touch each other's entries. Entries are
// written atomically and carry a checksum: an entry that does not read back whole is a miss,
// never a wrong texture.
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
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
  // The bytes of an image (its file, or the bytes embedded in a model). False when the file
  // cannot be read: such a texture is not cached.
  bool add_image(const TextureRef& ref);
  uint64_t value() const;

 private:
  std::vector<uint8_t> bytes_;
};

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
  TextureCache(std::filesystem::path dir, bool read);

  bool enabled() const { return !dir_.empty(); }

  // Thread-safe. False on a miss, or when the entry is damaged (it is then cooked again).
  bool find(uint64_t key, CachedTexture& out);
  // Thread-safe. Best effort: a failed write only costs the next cook an encode.
  void store(uint64_t key, const CookedTexture& texture, bool inferred_cutout,
             const std::vector<Diagnostic>& warnings);
  // Removes the entries (and stray temporary files) this cook neither found nor stored: the
  // folder holds what the pack's last cook used, no more.
  void prune();

 private:
  std::filesystem::path path_of(uint64_t key) const;

  std::filesystem::path dir_;
  bool read_ = true;
  std::mutex mutex_;
  std::set<std::string> used_;
};

// The folder that holds `pack`'s cached textures ("trees.mpk" -> OUT/.meadow-cook-cache.d/trees).
std::filesystem::path texture_cache_dir(const std::filesystem::path& out_dir, const std::string& pack);

}  // namespace meadow::cook
