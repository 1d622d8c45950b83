// libFuzzer target: the pack reader on untrusted bytes. Structure is validated with checksums
// off (a fuzzer rarely forges a checksum, and what lies behind it is what needs the fuzzing);
// every chunk the reader accepts is then decoded, every texture mip looked up and decoded.
#include <cstdint>
#include <vector>

#include "meadow/pack/reader.h"
#include "meadow/pack/texels.h"

using namespace meadow::pack;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (bool checksums : {false, true}) {
    ReadOptions options;
    options.verify_checksums = checksums;
    auto p = Pack::view({data, size}, options);
    if (!p) continue;
    std::vector<uint8_t> out;
    for (uint32_t i = 0; i < p->chunks().size(); ++i) {
      if (p->chunks()[i].raw_size > (64u << 20)) continue;  // validated, but not worth the memory
      out.resize(p->chunks()[i].raw_size);
      (void)p->decode(i, out);
    }
    const auto textures = p->table<Texture>();
    for (uint32_t t = 0; t < textures.size(); ++t)
      for (uint32_t face = 0; face < textures[t].face_count; ++face)
        for (uint32_t mip = 0; mip < textures[t].mip_count; ++mip)
          if (auto c = p->texture_mip(t, face, mip)) {
            const uint32_t w = mip_extent(textures[t].width, mip), h = mip_extent(textures[t].height, mip);
            std::vector<uint8_t> rgba;
            if (uint64_t(w) * h <= (1u << 20)) (void)decode_texels(TextureFormat(textures[t].format), w, h, p->stored(*c), rgba);
          }
    for (const Material& m : p->table<Material>()) (void)p->string(m.name);
  }
  return 0;
}
