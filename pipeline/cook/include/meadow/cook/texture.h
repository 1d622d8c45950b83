// Textures: decoded with stb_image, sized to powers of two, given a full mip chain. Colour
// textures are filtered in linear light and flagged sRGB; normal maps stay linear and are
// renormalized per mip; cutout textures keep their alpha-test coverage across mips.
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

struct CookedTexture {
  std::string name;
  uint32_t width = 0, height = 0;
  uint32_t faces = 1;
  uint32_t flags = 0;  // pack::kTexture* bits
  // mips[face * mip_count + level], RGBA8.
  std::vector<std::vector<uint8_t>> mips;
  uint32_t mip_count = 0;
  float alpha_coverage = 1;  // fraction of texels that pass the cutoff at level 0
  bool has_alpha = false;    // some texel is not fully opaque
  uint64_t bytes() const;
};

struct TextureOptions {
  uint32_t max_size = 2048;
  bool cutout = false;  // keep alpha-test coverage at `cutoff` in every mip
  float cutoff = 0.5f;
};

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
