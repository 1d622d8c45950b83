// Texels of a stored mip as RGBA8, for the few places that read texture data on the CPU (the
// viewer's sky light, the cooker's quality figures, tools and tests). The GPU reads BCn as
// stored; this decoder follows the specifications (S3TC, RGTC) with exact integer palettes
// (hardware may round an interpolated palette entry one step differently).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "meadow/pack/format.h"

namespace meadow::pack {

// Decodes one face of one mip (`width` x `height` texels: the mip's own extent) into
// `rgba` (width * height * 4 bytes, row-major). Channels a format lacks read as 0 (green, blue)
// and 255 (alpha). BC1 is RGB (GL_COMPRESSED_RGB_S3TC_DXT1): a block with colour0 <= colour1
// is in three-colour mode, whose fourth entry is black, and alpha is always 255. Returns false, leaving `rgba` empty, when `stored` is not the size that the format
// and extent call for (untrusted input: never reads past `stored`).
bool decode_texels(TextureFormat format, uint32_t width, uint32_t height, std::span<const uint8_t> stored,
                   std::vector<uint8_t>& rgba);

}  // namespace meadow::pack
