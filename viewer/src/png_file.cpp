#include "png_file.h"

#include <png.h>

#include <csetjmp>

#include "meadow/pack/writer.h"
#include "stop.h"

namespace meadow::view {

bool write_whole(const std::filesystem::path& path, std::span<const uint8_t> bytes) {
  return pack::write_file_atomic(path, bytes, {.sync = false, .on_temporary = stop::writing}).ok();
}

// libpng at zlib's fastest level with the Sub filter: a 960x540 frame in about 25 ms and
// 730 kB (stb_image_write took 175 ms for 910 kB, as long as drawing a frame on llvmpipe).
bool png_encode(int w, int h, const std::vector<uint8_t>& rgba, std::vector<uint8_t>& encoded) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  bool ok = png && info;
  if (!ok) {
    // nothing encoded
  } else if (setjmp(png_jmpbuf(png))) {  // libpng reports an error by a longjmp to here
    ok = false;
  } else {
    png_set_write_fn(
        png, &encoded,
        [](png_structp p, png_bytep data, png_size_t n) {
          auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(p));
          out->insert(out->end(), data, data + n);
        },
        nullptr);
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; ++y) png_write_row(png, rgba.data() + size_t(y) * size_t(w) * 4);
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  return ok;
}

bool write_png(const std::filesystem::path& path, int w, int h, const std::vector<uint8_t>& rgba) {
  std::vector<uint8_t> encoded;
  return png_encode(w, h, rgba, encoded) && write_whole(path, encoded);
}

}  // namespace meadow::view
