// The CPU block decoder, against blocks worked out by hand from the S3TC and RGTC
// specifications. (The cooker's tests check it against libsquish's own decoder too.)
#include <gtest/gtest.h>

#include "meadow/pack/texels.h"

using namespace meadow::pack;

namespace {
// A texel of a decoded image; past its end (a decode of the wrong size) it throws, failing the test.
std::vector<uint8_t> texel(const std::vector<uint8_t>& rgba, uint32_t width, uint32_t x, uint32_t y) {
  const size_t i = (size_t(y) * width + x) * 4;
  return {rgba.at(i), rgba.at(i + 1), rgba.at(i + 2), rgba.at(i + 3)};
}
using T = std::vector<uint8_t>;
}  // namespace

TEST(Texels, Bc1FourColourBlockInterpolatesThirds) {
  // colour0 = pure red (0xF800) > colour1 = pure blue (0x001F): four-colour mode. Indices of
  // the first row 0, 1, 2, 3; the rest 0.
  const std::vector<uint8_t> block = {0x00, 0xF8, 0x1F, 0x00, 0b11100100, 0, 0, 0};
  std::vector<uint8_t> rgba;
  ASSERT_TRUE(decode_texels(TextureFormat::BC1, 4, 4, block, rgba));
  EXPECT_EQ(texel(rgba, 4, 0, 0), (T{255, 0, 0, 255}));
  EXPECT_EQ(texel(rgba, 4, 1, 0), (T{0, 0, 255, 255}));
  EXPECT_EQ(texel(rgba, 4, 2, 0), (T{170, 0, 85, 255}));  // (2 * 255 + 0) / 3
  EXPECT_EQ(texel(rgba, 4, 3, 0), (T{85, 0, 170, 255}));
  EXPECT_EQ(texel(rgba, 4, 3, 3), (T{255, 0, 0, 255}));
}

TEST(Texels, Bc1ThreeColourBlockHasBlackAndStaysOpaque) {
  // colour0 <= colour1: three colours and black; this format is RGB, so alpha stays 255.
  const std::vector<uint8_t> block = {0x1F, 0x00, 0x00, 0xF8, 0b11100100, 0, 0, 0};
  std::vector<uint8_t> rgba;
  ASSERT_TRUE(decode_texels(TextureFormat::BC1, 4, 4, block, rgba));
  EXPECT_EQ(texel(rgba, 4, 2, 0), (T{127, 0, 127, 255}));  // the midpoint
  EXPECT_EQ(texel(rgba, 4, 3, 0), (T{0, 0, 0, 255}));
}

TEST(Texels, Bc3AlphaUsesEightOrSixLevelsByEndpointOrder) {
  // Alpha 255 > 0: eight levels. Colour white (both endpoints 0xFFFF, indices 0).
  std::vector<uint8_t> block = {255, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF, 0, 0, 0, 0};
  // Alpha indices, three bits a texel from bit 0: texel0 = 0, texel1 = 1, texel2 = 2, texel3 = 7.
  uint64_t bits = 0 | 1u << 3 | 2u << 6 | 7u << 9;
  for (int i = 0; i < 6; ++i) block[2 + size_t(i)] = uint8_t(bits >> (8 * i));
  std::vector<uint8_t> rgba;
  ASSERT_TRUE(decode_texels(TextureFormat::BC3, 4, 4, block, rgba));
  EXPECT_EQ(rgba[3], 255);
  EXPECT_EQ(rgba[7], 0);
  EXPECT_EQ(rgba[11], 218);  // (6 * 255 + 1 * 0) / 7
  EXPECT_EQ(rgba[15], 36);   // (1 * 255 + 6 * 0) / 7
  EXPECT_EQ(texel(rgba, 4, 0, 0), (T{255, 255, 255, 255}));
  // 0 <= 255: six levels, then 0 and 255 as entries 6 and 7.
  block[0] = 0;
  block[1] = 255;
  bits = 6u | 7u << 3 | 2u << 6;
  for (int i = 0; i < 6; ++i) block[2 + size_t(i)] = uint8_t(bits >> (8 * i));
  ASSERT_TRUE(decode_texels(TextureFormat::BC3, 4, 4, block, rgba));
  EXPECT_EQ(rgba[3], 0);
  EXPECT_EQ(rgba[7], 255);
  EXPECT_EQ(rgba[11], 51);  // (4 * 0 + 1 * 255) / 5
}

TEST(Texels, Bc4AndBc5FillRedAndGreenOnly) {
  // Red 200 > 100: eight levels. Texel 0 takes index 0, texel 1 index 1, texel 2 index 3 and
  // the last texel (15) index 7; the indices are three bits a texel, from the block's byte 2.
  std::vector<uint8_t> red = {200, 100, 0, 0, 0, 0, 0, 0};
  const uint64_t bits = 0u | 1u << 3 | 3u << 6 | uint64_t(7) << 45;
  for (int i = 0; i < 6; ++i) red[2 + size_t(i)] = uint8_t(bits >> (8 * i));
  std::vector<uint8_t> rgba;
  ASSERT_TRUE(decode_texels(TextureFormat::BC4, 4, 4, red, rgba));
  EXPECT_EQ(texel(rgba, 4, 0, 0), (T{200, 0, 0, 255}));
  EXPECT_EQ(texel(rgba, 4, 1, 0), (T{100, 0, 0, 255}));
  EXPECT_EQ(texel(rgba, 4, 2, 0), (T{171, 0, 0, 255}));  // (5 * 200 + 2 * 100) / 7
  EXPECT_EQ(texel(rgba, 4, 3, 3), (T{114, 0, 0, 255}));  // (1 * 200 + 6 * 100) / 7
  EXPECT_EQ(texel(rgba, 4, 1, 1), (T{200, 0, 0, 255}));
  // Green 30 <= 60: six levels, then 0 and 255. Texel 0: index 2 (a fifth of the way), texel 1
  // index 7 (255); red as above.
  std::vector<uint8_t> rg = red;
  rg.insert(rg.end(), {30, 60, 0, 0, 0, 0, 0, 0});
  const uint64_t gbits = 2u | 7u << 3;
  for (int i = 0; i < 6; ++i) rg[10 + size_t(i)] = uint8_t(gbits >> (8 * i));
  ASSERT_TRUE(decode_texels(TextureFormat::BC5, 4, 4, rg, rgba));
  EXPECT_EQ(texel(rgba, 4, 0, 0), (T{200, 36, 0, 255}));  // (4 * 30 + 1 * 60) / 5
  EXPECT_EQ(texel(rgba, 4, 1, 0), (T{100, 255, 0, 255}));
  EXPECT_EQ(texel(rgba, 4, 2, 3), (T{200, 30, 0, 255}));
}

TEST(Texels, PartialBlocksOfSmallMipsAreCroppedAndWrongSizesRefused) {
  const std::vector<uint8_t> block = {0x00, 0xF8, 0x1F, 0x00, 0b11100100, 0, 0, 0};
  std::vector<uint8_t> rgba;
  ASSERT_TRUE(decode_texels(TextureFormat::BC1, 2, 1, block, rgba));
  ASSERT_EQ(rgba.size(), 8u);
  EXPECT_EQ(texel(rgba, 2, 1, 0), (T{0, 0, 255, 255}));
  EXPECT_FALSE(decode_texels(TextureFormat::BC1, 8, 4, block, rgba)) << "8x4 needs two blocks";
  EXPECT_TRUE(rgba.empty());
  EXPECT_FALSE(decode_texels(TextureFormat(200), 4, 4, block, rgba));
  const std::vector<uint8_t> plain = {1, 2, 3, 4, 5, 6, 7, 8};
  ASSERT_TRUE(decode_texels(TextureFormat::RGBA8, 2, 1, plain, rgba));
  EXPECT_EQ(rgba, plain);
  ASSERT_TRUE(decode_texels(TextureFormat::RG8, 2, 2, plain, rgba));
  EXPECT_EQ(texel(rgba, 2, 1, 1), (T{7, 8, 0, 255}));
}
