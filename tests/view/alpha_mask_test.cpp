// The alpha masks the depth passes sample (runtime/alpha_mask.h), without GL: BC3's alpha
// blocks decoded by hand (alpha_mask_gl_test.cpp checks them against llvmpipe's decoding).
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "bc3_blocks.h"
#include "runtime/alpha_mask.h"

using namespace meadow::view;
using meadow::pack::TextureFormat;
using meadow::test::bc3_block;

TEST(AlphaMask, TakesTheAlphaOfPlainTexels) {
  const std::vector<uint8_t> rgba = {1, 2, 3, 40, 5, 6, 7, 80, 9, 10, 11, 120};
  EXPECT_EQ(alpha_mask_of(TextureFormat::RGBA8, rgba, 3, 1), (std::vector<uint8_t>{40, 80, 120}));
  EXPECT_TRUE(alpha_mask_of(TextureFormat::RGBA8, rgba, 2, 2).empty()) << "too short for 2x2";
  EXPECT_TRUE(alpha_mask_of(TextureFormat::BC1, std::vector<uint8_t>(8), 4, 4).empty()) << "BC1 has no mask";
  EXPECT_TRUE(has_alpha_mask(TextureFormat::BC3));
  EXPECT_FALSE(has_alpha_mask(TextureFormat::BC5));
}

TEST(AlphaMask, DecodesBothOfBC3sPalettes) {
  const std::array<int, 16> ramp = {0, 1, 2, 3, 4, 5, 6, 7, 7, 6, 5, 4, 3, 2, 1, 0};
  // The first endpoint larger: six steps between them (rounded as llvmpipe rounds them).
  const std::vector<uint8_t> eight = alpha_mask_of(TextureFormat::BC3, bc3_block(255, 0, ramp), 4, 4);
  ASSERT_EQ(eight.size(), 16u);
  EXPECT_EQ(std::vector<uint8_t>(eight.begin(), eight.begin() + 8), (std::vector<uint8_t>{255, 0, 219, 183, 146, 110, 73, 37}));
  EXPECT_EQ(eight[8], 37);
  EXPECT_EQ(eight[15], 255);
  // Otherwise four steps, then 0 and 255.
  const std::vector<uint8_t> six = alpha_mask_of(TextureFormat::BC3, bc3_block(10, 200, ramp), 4, 4);
  EXPECT_EQ(std::vector<uint8_t>(six.begin(), six.begin() + 8), (std::vector<uint8_t>{10, 200, 47, 85, 123, 161, 0, 255}));
}

TEST(AlphaMask, CutsABlockAtTheMipsEdges) {
  // A 6x3 mip: two blocks across, one down; each texel's index is its column in the block.
  std::array<int, 16> cols{};
  for (int t = 0; t < 16; ++t) cols[size_t(t)] = t % 4 == 0 ? 0 : 1;
  std::vector<uint8_t> data = bc3_block(100, 50, cols);
  const std::vector<uint8_t> right = bc3_block(7, 9, cols);
  data.insert(data.end(), right.begin(), right.end());
  const std::vector<uint8_t> a = alpha_mask_of(TextureFormat::BC3, data, 6, 3);
  ASSERT_EQ(a.size(), 18u);
  for (int y = 0; y < 3; ++y)
    EXPECT_EQ(std::vector<uint8_t>(a.begin() + 6 * y, a.begin() + 6 * y + 6), (std::vector<uint8_t>{100, 50, 50, 50, 7, 9})) << y;
  EXPECT_TRUE(alpha_mask_of(TextureFormat::BC3, std::vector<uint8_t>(16), 6, 3).empty()) << "one block for two";
}

