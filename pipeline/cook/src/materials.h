// A pack's materials and their textures: decoded, cutout decided, mipmapped, encoded (or read
// back from the pack's texture cache), and written as the Materials and Textures chunks.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "builder.h"
#include "meadow/cook/texture_cache.h"

namespace meadow::cook {

// A texture cache key begun with what every cached texture depends on: what it is, the
// cooker, the pack format, the encoder and its settings.
TextureKey texture_key(const char* what, const EncodeOptions& encode);

// The texture cache folder of a pack, or none when the cache is off.
std::filesystem::path texture_cache_of(const CookSettings& st, const std::string& pack_file);

EncodeOptions encode_options(const CookSettings& st);

// The report's texture figures, and a note for each texture the quality floor kept RGBA8.
void report_textures(PackReport& report, const std::vector<CookedTexture>& textures);

class MaterialTable {
 public:
  MaterialTable(Built& b, const CookSettings& st);

  // Adds a material; returns its index in the pack.
  uint32_t add(const SourceMaterial& m);

  // Decodes and cooks every texture and decides cutout; after this, alpha_mode() is final.
  void cook();

  // A material's alpha mode, cutout inferred from its texture included (after cook()).
  pack::AlphaMode alpha_mode(uint32_t material) const;

  // Writes Materials and Textures (cooking the textures first if cook() was not called).
  void write(pack::PackBuilder& pack);

 private:
  struct Job {
    size_t material;
    int role;  // 0 base colour (+ alpha mask), 1 normal
  };
  // A job's images, their bytes read (see read_image).
  struct Images {
    TextureRef base, alpha, normal;
  };

  // The name the cooked texture carries in the pack.
  static std::string texture_name(const SourceMaterial& m, int role);
  // Adds to `key` the rest of what decides the job's texture (false: an image is unreadable).
  bool key_of(const Job& job, const Images& images, TextureKey& key) const;
  // Decodes, filters and encodes job k's texture (tex_status_[k] 1 on success).
  void cook_one(size_t k, const Images& images);
  void write_rows(pack::PackBuilder& pack);

  std::vector<Job> tex_jobs_;
  std::vector<CookedTexture> cooked_tex_;
  std::vector<Diagnostics> tex_diags_;
  std::vector<int> tex_status_;  // 1 ok, 0 fallback
  std::vector<uint8_t> tex_inferred_;  // not vector<bool>: jobs write neighbouring entries at once
  bool textures_cooked_ = false;
  Built& b_;
  unsigned jobs_;
  EncodeOptions encode_;
  TextureCache cache_;
  std::vector<SourceMaterial> materials_;
};

}  // namespace meadow::cook
