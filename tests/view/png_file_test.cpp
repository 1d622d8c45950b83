// The viewer's PNG frames without GL: what png_encode writes decodes to the same pixels, and
// write_png leaves a whole file (or none).
#include <gtest/gtest.h>

#include <stb_image.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "png_file.h"

using namespace meadow;
namespace fs = std::filesystem;

namespace {

std::vector<uint8_t> pattern(int w, int h) {
  std::vector<uint8_t> rgba(size_t(w) * size_t(h) * 4);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t(i * 37 + i / 7);
  return rgba;
}

}  // namespace

TEST(PngFile, EncodedFrameDecodesToTheSamePixels) {
  const int w = 13, h = 7;
  const std::vector<uint8_t> rgba = pattern(w, h);
  std::vector<uint8_t> encoded;
  ASSERT_TRUE(view::png_encode(w, h, rgba, encoded));
  int dw = 0, dh = 0, channels = 0;
  uint8_t* decoded = stbi_load_from_memory(encoded.data(), int(encoded.size()), &dw, &dh, &channels, 4);
  ASSERT_NE(decoded, nullptr);
  EXPECT_EQ(dw, w);
  EXPECT_EQ(dh, h);
  EXPECT_EQ(channels, 4);
  EXPECT_EQ(std::vector<uint8_t>(decoded, decoded + rgba.size()), rgba) << "top row first, every byte kept";
  stbi_image_free(decoded);
}

TEST(PngFile, WritePngLeavesTheWholeFileAndNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / ("meadow_png_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::vector<uint8_t> rgba = pattern(4, 3);
  ASSERT_TRUE(view::write_png(dir / "frame.png", 4, 3, rgba));
  int w = 0, h = 0, channels = 0;
  uint8_t* decoded = stbi_load((dir / "frame.png").c_str(), &w, &h, &channels, 4);
  ASSERT_NE(decoded, nullptr);
  EXPECT_EQ(std::vector<uint8_t>(decoded, decoded + rgba.size()), rgba);
  stbi_image_free(decoded);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1) << "the temporary was renamed";
  EXPECT_FALSE(view::write_png(dir / "missing" / "frame.png", 4, 3, rgba)) << "a folder that is not there";
  fs::remove_all(dir);
}
