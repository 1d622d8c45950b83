// BC3 blocks for the alpha mask's tests (alpha_mask_test.cpp, alpha_mask_gl_test.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace meadow::test {

// A BC3 block: the alpha endpoints, a 3-bit index per texel (rows of four), and a colour block
// of zeros.
inline std::vector<uint8_t> bc3_block(uint8_t a0, uint8_t a1, const std::array<int, 16>& index) {
  std::vector<uint8_t> b(16, 0);
  b[0] = a0;
  b[1] = a1;
  uint64_t bits = 0;
  for (int t = 0; t < 16; ++t) bits |= uint64_t(index[size_t(t)] & 7) << (3 * t);
  for (int k = 0; k < 6; ++k) b[size_t(2 + k)] = uint8_t(bits >> (8 * k));
  return b;
}

}  // namespace meadow::test
