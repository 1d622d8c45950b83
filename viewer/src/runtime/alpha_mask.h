// The alpha of a cutout material's texture on its own, for the passes that only test it.
//
// The depth passes (the camera's prepass, the sun's cascades, the lamps' maps, the sky
// occluder) read nothing of a leaf card's texture but its alpha, and a software rasterizer
// decodes a BC3 block for every texel it fetches, colour and all. On a software renderer an R8
// copy of the alpha (of a BC3 or RGBA8 texture, not a cubemap), decoded once when the mip
// arrives, is what those passes sample instead; the shading passes keep the texture itself.
// The values are llvmpipe's own decoding of the blocks, texel for texel
// (tests/view/alpha_mask_gl_test.cpp reads both through a shader), so an alpha test or a
// sample's coverage changes only where llvmpipe blends two mips a little otherwise for the
// compressed texture (docs/rendering.md, "Alpha masks for the depth passes").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "meadow/pack/format.h"

namespace meadow::view {

// Whether alpha_mask_of reads this format's alpha: BC3 and RGBA8 (the formats the cooker gives a
// texture with alpha).
bool has_alpha_mask(pack::TextureFormat format);

// One mip's alpha, `width` x `height` texels in rows, from its stored texels or blocks (the
// blocks' partial right and bottom edges cut off). Empty when the format has none or `data`
// is shorter than the mip.
std::vector<uint8_t> alpha_mask_of(pack::TextureFormat format, std::span<const uint8_t> data, uint32_t width,
                                   uint32_t height);

}  // namespace meadow::view
