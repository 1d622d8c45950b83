// A small pack holding every chunk kind, built in code, shared by the pack tests.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "meadow/pack/writer.h"

namespace meadow::test {

struct SampleVertex {
  float position[3];
  int8_t normal[4];  // octahedral xy, zw zero
  uint16_t uv[2];
};
static_assert(sizeof(SampleVertex) == 20);

struct SampleGeometry {
  std::vector<SampleVertex> vertices;
  std::vector<uint32_t> indices;
};

// An n x n vertex grid, two triangles per cell.
SampleGeometry make_grid(uint32_t n);

// Builds the sample pack. Chunk order (TOC indices) is part of what tests rely on:
enum SampleChunk : uint32_t {
  kSampleLayouts = 0,
  kSampleVertices = 1,   // meshopt vertex codec
  kSampleIndices = 2,    // meshopt index codec, 16-bit
  kSampleRawIndices = 3, // raw, 32-bit (a coarser LOD)
  kSampleBatches = 4,
  kSampleMeshes = 5,
  kSampleMaterials = 6,
  kSampleTextures = 7,
  kSampleFirstMip = 8,   // 3 mips of texture 0, then 6 faces x 2 mips of the cubemap
  kSampleInstances = 23,
  kSampleLights = 24,
  // ... tour, paths, sky, settings, pack references, then:
  kSampleCameraBounds = 31,
  kSampleGroundGrid = 32,
  kSampleGroundHeights = 33,
};
pack::PackBuilder make_sample_builder(pack::PackKind kind = pack::PackKind::Model);
std::vector<uint8_t> make_sample_pack();

// Recomputes every chunk checksum and the content hash, so that a test that patches one field
// sees the error for that field rather than a checksum mismatch.
void reseal(std::vector<uint8_t>& bytes);

template <class T>
T read_at(const std::vector<uint8_t>& b, size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof v);
  return v;
}
template <class T>
void write_at(std::vector<uint8_t>& b, size_t offset, const T& v) {
  std::memcpy(b.data() + offset, &v, sizeof v);
}

pack::ChunkEntry entry(const std::vector<uint8_t>& bytes, uint32_t chunk);
void set_entry(std::vector<uint8_t>& bytes, uint32_t chunk, const pack::ChunkEntry& e);

}  // namespace meadow::test
