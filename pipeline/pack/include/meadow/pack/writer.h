// Building and writing packs. The builder encodes payloads as they are added and lays out the
// file deterministically: chunks in the order they were added, the string table last, offsets
// aligned, padding zeroed. The same calls give the same bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "meadow/pack/error.h"
#include "meadow/pack/format.h"

namespace meadow::pack {

// The stored bytes of an Indices chunk, encoded apart from any builder (encode_indices), so
// that they can be encoded on one thread while a builder encodes the vertices on another.
struct EncodedIndices {
  std::vector<uint8_t> stored;
  uint64_t count = 0, vertex_count = 0;
  uint32_t index_size = 0;
  Codec codec = Codec::Raw;
};

// A triangle list over `vertex_count` vertices, checked and encoded as add_indices stores it:
// 2- or 4-byte indices, every one below vertex_count.
Result<EncodedIndices> encode_indices(std::span<const uint32_t> indices, uint32_t index_size,
                                      uint64_t vertex_count, Codec codec);

class PackBuilder {
 public:
  explicit PackBuilder(PackKind kind);

  PackKind kind() const { return kind_; }

  // Interns a string; the same text always yields the same reference. Text with an embedded
  // NUL is cut at the NUL.
  StringRef add_string(std::string_view text);

  // Appends a table chunk holding `rows` verbatim and returns its TOC index. The builder does
  // not validate row contents: the reader does.
  template <TableRow T>
  uint32_t add_table(std::span<const T> rows, uint16_t flags = kChunkRequired) {
    const auto* p = reinterpret_cast<const uint8_t*>(rows.data());
    return add_chunk(uint32_t(TableKind<T>::value), Codec::Raw, flags,
                     std::vector<uint8_t>(p, p + rows.size_bytes()), rows.size_bytes(),
                     rows.size(), sizeof(T), 0, 0);
  }
  template <TableRow T>
  uint32_t add_row(const T& row, uint16_t flags = kChunkRequired) {
    return add_table(std::span<const T>(&row, 1), flags);
  }

  // Interleaved vertices described by VertexLayout `layout` of the pack's VertexLayouts table.
  // MeshoptVertex needs a stride that is a multiple of 4 and at most kMaxVertexStride.
  Result<uint32_t> add_vertices(std::span<const uint8_t> vertices, uint32_t stride,
                                uint32_t layout, Codec codec);

  // A triangle list over the Vertices chunk `vertex_chunk` (a TOC index returned earlier),
  // stored with 2- or 4-byte indices. Every index must be below that chunk's vertex count.
  Result<uint32_t> add_indices(std::span<const uint32_t> indices, uint32_t index_size,
                               uint32_t vertex_chunk, Codec codec);
  // The same chunk from indices encode_indices encoded; `vertex_chunk` must hold the vertex
  // count they were encoded against.
  Result<uint32_t> add_indices(EncodedIndices encoded, uint32_t vertex_chunk);

  // One mip level of one face of texture `texture` (an index into the Textures table), as
  // blocks of `block_bytes` (texture_block_bytes of the texture's format).
  uint32_t add_texture_mip(uint32_t texture, uint32_t face, uint32_t mip,
                           std::span<const uint8_t> blocks, uint32_t block_bytes);

  // The ground heightfield: a GroundGrid row, then its GroundHeights (grid.columns * grid.rows
  // samples, row by row). Returns the TOC index of the GroundHeights chunk.
  uint32_t add_ground(const GroundGrid& grid, std::span<const float> heights,
                      uint16_t flags = kChunkRequired);

  // The general form, for kinds without a helper and for tests that need a malformed chunk.
  uint32_t add_chunk(uint32_t kind, Codec codec, uint16_t flags, std::vector<uint8_t> stored,
                     uint64_t raw_size, uint64_t count, uint32_t stride, uint32_t param0,
                     uint32_t param1);

  uint32_t chunk_count() const { return uint32_t(chunks_.size()); }
  // The entry of a chunk added earlier (offset and final position are set by serialize()).
  const ChunkEntry& entry(uint32_t chunk) const { return chunks_[chunk].entry; }

  // The finished file.
  std::vector<uint8_t> serialize() const;

 private:
  struct Pending {
    ChunkEntry entry;
    std::vector<uint8_t> stored;
  };

  // The vertex count of Vertices chunk `chunk`, or why indices cannot refer to it.
  Result<uint64_t> vertex_count_of(uint32_t chunk) const;

  PackKind kind_;
  std::vector<Pending> chunks_;
  std::vector<char> strings_{'\0'};
  std::map<std::string, uint32_t, std::less<>> string_offsets_;
};

// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed to disk,
// then renamed over `path`. On failure the previous file at `path` is untouched and the
// temporary file is removed.
struct WriteOptions {
  // Also flush the file, and after the rename its folder, to the disk (fsync), so that the
  // new file survives a power cut or an OS crash. Without it the write is as atomic for every
  // reader and against a failed or interrupted writer, but a crash of the machine itself may
  // leave the old file or an empty one.
  bool sync = true;
  // Told the temporary file's path once it exists, and null once it has been renamed or
  // removed: a process that may be ended in the middle of a write (the viewer's watchdog) can
  // then remove it. Called from the writing thread.
  void (*on_temporary)(const char* path) = nullptr;
};
Status write_file_atomic(const std::filesystem::path& path, std::span<const uint8_t> bytes,
                         const WriteOptions& options = {});

// Removes the temporary files that killed writers left in `dir` (".NAME.tmp-XXXXXX", which
// write_file_atomic keeps locked while it lives), leaving those of live writers, in this process
// or another, alone. Returns how many it removed.
size_t remove_stale_temporaries(const std::filesystem::path& dir);

inline Status write_pack(const PackBuilder& builder, const std::filesystem::path& path) {
  return write_file_atomic(path, builder.serialize());
}

// XXH64 with seed 0, the hash of chunk checksums.
uint64_t hash_bytes(std::span<const uint8_t> bytes);

// The header's content hash of a whole pack file: XXH64 (seed 0) of every byte, with the
// content_hash field itself read as zero. `file` must hold at least a FileHeader.
uint64_t content_hash(std::span<const uint8_t> file);

}  // namespace meadow::pack
