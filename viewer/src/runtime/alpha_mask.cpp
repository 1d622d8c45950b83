#include "runtime/alpha_mask.h"

#include <array>

namespace meadow::view {

namespace {

// A BC3 block's alpha: two endpoints and a 3-bit index per texel (16 texels, rows of four,
// least significant bits first). With the first endpoint the larger, six values between them;
// otherwise four, and 0 and 255. The values between are rounded as llvmpipe (Mesa 22.3) decodes
// them, which alpha_mask_gl_test measured over every pair of endpoints: the first endpoint plus
// the difference times a weight of i/7 (or i/5) in 256ths, the weight rounded down from 255ths,
// the product rounded down. That is up to 2 levels in 255 from the exact i/7 (209 and 0 at i
// = 6 give 31, not 29), which is why this is not the pack library's decoder (texels.cpp, exact).
std::array<uint8_t, 16> bc3_alpha(const uint8_t* block) {
  const int a0 = block[0], a1 = block[1];
  std::array<uint8_t, 8> palette{};
  palette[0] = uint8_t(a0);
  palette[1] = uint8_t(a1);
  const int steps = a0 > a1 ? 7 : 5;
  for (int i = 1; i < steps; ++i) palette[size_t(i + 1)] = uint8_t(a0 + (((a1 - a0) * (i * 255 / steps)) >> 8));
  if (steps == 5) {
    palette[6] = 0;
    palette[7] = 255;
  }
  uint64_t bits = 0;
  for (int b = 0; b < 6; ++b) bits |= uint64_t(block[2 + b]) << (8 * b);
  std::array<uint8_t, 16> out{};
  for (int t = 0; t < 16; ++t) out[size_t(t)] = palette[(bits >> (3 * t)) & 7];
  return out;
}

}  // namespace

bool has_alpha_mask(pack::TextureFormat format) {
  return format == pack::TextureFormat::BC3 || format == pack::TextureFormat::RGBA8;
}

std::vector<uint8_t> alpha_mask_of(pack::TextureFormat format, std::span<const uint8_t> data, uint32_t width,
                                   uint32_t height) {
  std::vector<uint8_t> out;
  if (format == pack::TextureFormat::RGBA8) {
    if (data.size() < uint64_t(width) * height * 4) return out;
    out.resize(size_t(width) * height);
    for (size_t i = 0; i < out.size(); ++i) out[i] = data[4 * i + 3];
  } else if (format == pack::TextureFormat::BC3) {
    const uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
    if (data.size() < uint64_t(bw) * bh * 16) return out;
    out.resize(size_t(width) * height);
    for (uint32_t by = 0; by < bh; ++by)
      for (uint32_t bx = 0; bx < bw; ++bx) {
        const std::array<uint8_t, 16> a = bc3_alpha(data.data() + (size_t(by) * bw + bx) * 16);
        for (uint32_t y = 0; y < 4 && by * 4 + y < height; ++y)
          for (uint32_t x = 0; x < 4 && bx * 4 + x < width; ++x)
            out[size_t(by * 4 + y) * width + bx * 4 + x] = a[y * 4 + x];
      }
  }
  return out;
}

}  // namespace meadow::view
