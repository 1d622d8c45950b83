#include "meadow/pack/texels.h"

#include <cstring>

namespace meadow::pack {

namespace {

uint16_t u16(const uint8_t* p) { return uint16_t(p[0] | p[1] << 8); }

// A 565 colour widened to 8 bits a channel by bit replication, as GPUs do.
void unpack565(uint16_t c, uint8_t out[3]) {
  const uint32_t r = c >> 11 & 31, g = c >> 5 & 63, b = c & 31;
  out[0] = uint8_t(r << 3 | r >> 2);
  out[1] = uint8_t(g << 2 | g >> 4);
  out[2] = uint8_t(b << 3 | b >> 2);
}

// BC1's colour block into 16 RGBA texels. `four_colour` forces the four-colour mode (BC3's
// colour block always uses it).
void colour_block(const uint8_t* b, bool four_colour, uint8_t out[16][4]) {
  const uint16_t c0 = u16(b), c1 = u16(b + 2);
  uint8_t palette[4][4];
  unpack565(c0, palette[0]);
  unpack565(c1, palette[1]);
  palette[0][3] = palette[1][3] = 255;
  for (int c = 0; c < 3; ++c) {
    if (four_colour || c0 > c1) {
      palette[2][c] = uint8_t((2 * palette[0][c] + palette[1][c]) / 3);
      palette[3][c] = uint8_t((palette[0][c] + 2 * palette[1][c]) / 3);
    } else {
      palette[2][c] = uint8_t((palette[0][c] + palette[1][c]) / 2);
      palette[3][c] = 0;
    }
  }
  palette[2][3] = palette[3][3] = 255;  // BC1 here is RGB: its 1-bit alpha mode is not used
  const uint32_t bits = uint32_t(b[4]) | uint32_t(b[5]) << 8 | uint32_t(b[6]) << 16 | uint32_t(b[7]) << 24;
  for (int i = 0; i < 16; ++i) std::memcpy(out[i], palette[bits >> (2 * i) & 3], 4);
}

// An RGTC / BC3-alpha block (two 8-bit endpoints, 3-bit indices) into 16 values.
void value_block(const uint8_t* b, uint8_t out[16]) {
  const uint32_t v0 = b[0], v1 = b[1];
  uint8_t palette[8];
  palette[0] = uint8_t(v0);
  palette[1] = uint8_t(v1);
  if (v0 > v1) {
    for (uint32_t i = 1; i < 7; ++i) palette[i + 1] = uint8_t(((7 - i) * v0 + i * v1) / 7);
  } else {
    for (uint32_t i = 1; i < 5; ++i) palette[i + 1] = uint8_t(((5 - i) * v0 + i * v1) / 5);
    palette[6] = 0;
    palette[7] = 255;
  }
  uint64_t bits = 0;
  for (int i = 0; i < 6; ++i) bits |= uint64_t(b[2 + i]) << (8 * i);
  for (int i = 0; i < 16; ++i) out[i] = palette[bits >> (3 * i) & 7];
}

}  // namespace

bool decode_texels(TextureFormat format, uint32_t width, uint32_t height, std::span<const uint8_t> stored,
                   std::vector<uint8_t>& rgba) {
  rgba.clear();
  const uint32_t block_bytes = texture_block_bytes(format);
  if (block_bytes == 0 || width == 0 || height == 0 || width > kMaxTextureSize || height > kMaxTextureSize)
    return false;
  if (stored.size() != mip_blocks(format, width, height, 0) * block_bytes) return false;
  rgba.assign(size_t(width) * height * 4, 0);
  if (!texture_format_compressed(format)) {
    const uint32_t channels = block_bytes;
    for (size_t i = 0; i < size_t(width) * height; ++i) {
      for (uint32_t c = 0; c < channels; ++c) rgba[i * 4 + c] = stored[i * channels + c];
      if (channels < 4) rgba[i * 4 + 3] = 255;
    }
    return true;
  }
  const uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
  for (uint32_t by = 0; by < bh; ++by)
    for (uint32_t bx = 0; bx < bw; ++bx) {
      const uint8_t* b = stored.data() + (size_t(by) * bw + bx) * block_bytes;
      uint8_t texels[16][4] = {};
      uint8_t values[16];
      switch (format) {
        case TextureFormat::BC1: colour_block(b, false, texels); break;
        case TextureFormat::BC3:
          colour_block(b + 8, true, texels);
          value_block(b, values);
          for (int i = 0; i < 16; ++i) texels[i][3] = values[i];
          break;
        case TextureFormat::BC4:
          value_block(b, values);
          for (int i = 0; i < 16; ++i) texels[i][0] = values[i], texels[i][3] = 255;
          break;
        case TextureFormat::BC5:
          value_block(b, values);
          for (int i = 0; i < 16; ++i) texels[i][0] = values[i], texels[i][3] = 255;
          value_block(b + 8, values);
          for (int i = 0; i < 16; ++i) texels[i][1] = values[i];
          break;
        default: return false;
      }
      for (uint32_t y = 0; y < 4 && by * 4 + y < height; ++y)
        for (uint32_t x = 0; x < 4 && bx * 4 + x < width; ++x)
          std::memcpy(&rgba[((size_t(by) * 4 + y) * width + bx * 4 + x) * 4], texels[y * 4 + x], 4);
    }
  return true;
}

}  // namespace meadow::pack
