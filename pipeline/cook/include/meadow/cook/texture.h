// Textures: decoded with stb_image, sized to powers of two, given a full mip chain. Colour
// textures are filtered in linear light and flagged sRGB; normal maps stay linear and are
// renormalized per mip; cutout textures keep their alpha-test coverage across mips. Then every
// mip is block-compressed for the GPU (libsquish): BC1 for opaque colour, BC3 for colour with
// alpha, BC5 for normal maps (x and y; a shader that samples one rebuilds z from them: none
// of today's shaders samples normal maps).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "meadow/cook/diagnostics.h"
#include "meadow/cook/source.h"
#include "meadow/pack/writer.h"

namespace meadow::cook {

enum class TextureUsage { Color, Normal };

// What encode_texture measured: for the report, and for the cooker's own quality floor.
struct TextureQuality {
  double psnr_db = 0;      // RGB of mip 0 (every face) against the RGBA8 mips; inf if lossless
  double encode_ms = 0;    // compressing every mip of every face
  double max_coverage_error = 0;  // cutout: worst |coverage - RGBA8 coverage| over the mips
  uint64_t rgba8_bytes = 0;       // what the mips took before compression
  std::string fit;                // the colour fit used: "range" (fast) or "cluster"
  std::string kept_rgba8;  // why compression was refused (quality below the floor), or empty
};

struct CookedTexture {
  std::string name;
  uint32_t width = 0, height = 0;
  uint32_t faces = 1;
  uint32_t flags = 0;  // pack::kTexture* bits
  uint8_t format = 0;  // pack::TextureFormat of `mips`; RGBA8 until encode_texture
  // mips[face * mip_count + level], in `format` (blocks of texture_block_bytes).
  std::vector<std::vector<uint8_t>> mips;
  uint32_t mip_count = 0;
  float alpha_coverage = 1;  // fraction of texels that pass the cutoff at level 0
  float cutoff = 0.5f;       // the alpha test that kTextureCutoutCoverage keeps
  bool has_alpha = false;    // some texel is not fully opaque
  bool cached = false;       // read back from the texture cache: `quality` is the first cook's
  TextureQuality quality;
  uint64_t bytes() const;
};

struct TextureOptions {
  uint32_t max_size = 2048;
  bool cutout = false;  // keep alpha-test coverage at `cutoff` in every mip
  float cutoff = 0.5f;
};

// Names the block encoder and its settings; part of every cache key, so a change to either
// cooks textures again.
inline constexpr const char* kTextureEncoder = "squish-1.15/range-or-cluster-40dB/cutout-alpha-1";

struct EncodeOptions {
  bool compress = true;          // false: keep RGBA8 (meadow-cook --raw-textures)
  double target_psnr_db = 40.0;  // the fast colour fit is kept when it reaches this
  double min_psnr_db = 36.0;     // below this a colour texture stays RGBA8, and the report says so
};

// squish's colour fits: Range is fast; Cluster takes 10-20 times as long for 1.5-3.5 dB more.
enum class ColourFit { Range, Cluster };

// Block-compresses every mip of `t` (RGBA8 from cook_texture or cook_cubemap) in place and
// fills t.quality. Deterministic: the same texels give the same blocks. A cutout texture's
// alpha blocks keep every texel on its side of the alpha test, so each mip's coverage is the
// RGBA8 mip's exactly.
void encode_texture(CookedTexture& t, const EncodeOptions& options);

// Compresses one RGBA8 image of `w` x `h` texels to `format` (a BCn format): blocks in rows,
// partial blocks at the right and bottom edges.
std::vector<uint8_t> encode_blocks(const std::vector<uint8_t>& rgba, uint32_t w, uint32_t h, pack::TextureFormat format,
                                   ColourFit fit = ColourFit::Cluster);

// Fraction of texels whose alpha passes `cutoff` (RGBA8).
double alpha_coverage(const std::vector<uint8_t>& rgba, float cutoff);

// Decodes an image file or in-memory encoded image (a TextureRef), RGBA8. Fails with a
// diagnostic naming the file when it cannot be decoded.
bool decode_image(const TextureRef& ref, std::vector<uint8_t>& rgba, uint32_t& w, uint32_t& h,
                  int& channels, Diagnostics& diags);

// Resizes to powers of two (at most options.max_size) and builds the mip chain.
CookedTexture cook_texture(std::string name, std::vector<uint8_t> rgba, uint32_t w, uint32_t h,
                           TextureUsage usage, const TextureOptions& options);

// Six faces (+X -X +Y -Y +Z -Z) of equal, square size into one sRGB cubemap.
bool cook_cubemap(std::string name, const std::array<TextureRef, 6>& faces, uint32_t max_size,
                  CookedTexture& out, Diagnostics& diags);

// The visible stand-in for a missing texture: a magenta and grey checker.
CookedTexture checker_texture();

// Appends a Textures table and one TextureData chunk per face and mip.
void write_textures(pack::PackBuilder& pack, const std::vector<CookedTexture>& textures);

}  // namespace meadow::cook
