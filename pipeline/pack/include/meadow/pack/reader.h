// Reading packs. A pack is untrusted input: Pack::open validates every byte it will expose
// before returning, and never reads outside the file, whatever it contains.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "meadow/pack/error.h"
#include "meadow/pack/format.h"

namespace meadow::pack {

struct ReadOptions {
  // Per-chunk checksums and the header's content hash. Costs one pass over the file.
  bool verify_checksums = true;
  // Decode every meshopt chunk into scratch memory and check every vertex index. A loader that
  // decodes every chunk anyway may turn this off: decode() checks the same things.
  bool verify_payloads = true;
  // Threads that decode the payloads (each chunk on one); an error is always the first
  // failing chunk's, whatever the number.
  unsigned payload_jobs = 1;
};

class Pack {
 public:
  // Reads the file into memory the Pack owns (never a mapping of the file, which a file cut
  // short under it would turn into a fault) and validates it.
  static Result<Pack> open(const std::filesystem::path& path, const ReadOptions& options = {});
  // Validates a pack held in memory; the Pack keeps the bytes.
  static Result<Pack> from_bytes(std::vector<uint8_t> bytes, const ReadOptions& options = {});
  // Validates bytes the caller keeps alive for as long as the returned Pack is used.
  static Result<Pack> view(std::span<const uint8_t> bytes, const ReadOptions& options = {});

  Pack(Pack&&) noexcept;
  Pack& operator=(Pack&&) noexcept;
  ~Pack();

  const FileHeader& header() const { return header_; }
  PackKind kind() const { return PackKind(header_.kind); }
  uint64_t size() const { return bytes_.size(); }
  std::span<const uint8_t> bytes() const { return bytes_; }

  std::span<const ChunkEntry> chunks() const { return toc_; }
  // The chunk's bytes as stored: for Raw chunks, the data itself, ready to upload.
  std::span<const uint8_t> stored(uint32_t chunk) const;

  // The first chunk of a kind, if any.
  std::optional<uint32_t> find(ChunkKind kind) const;

  // A table chunk's rows; empty when the pack has no such chunk. Valid while the Pack lives.
  template <TableRow T>
  std::span<const T> table() const {
    auto c = find(TableKind<T>::value);
    if (!c) return {};
    auto s = stored(*c);
    return {reinterpret_cast<const T*>(s.data()), s.size() / sizeof(T)};
  }
  template <TableRow T>
  const T* single() const {
    auto t = table<T>();
    return t.empty() ? nullptr : t.data();
  }

  // The GroundHeights samples of the pack's GroundGrid (validated: columns * rows of them, each
  // finite or kNoGround); empty when the pack has no ground.
  std::span<const float> ground_heights() const;

  // A string of the string table; references were validated by open().
  std::string_view string(StringRef ref) const;

  // Decodes a Vertices or Indices chunk (or copies any Raw chunk) into `out`, which must hold
  // exactly raw_size bytes. For Indices, every index is checked against the vertex count of
  // the chunk it refers to. Safe on any bytes; never writes outside `out`.
  Status decode(uint32_t chunk, std::span<uint8_t> out) const;

  // The TOC index of the TextureData chunk holding (texture, face, mip); validated to exist.
  std::optional<uint32_t> texture_mip(uint32_t texture, uint32_t face, uint32_t mip) const;

  // Tells the system that `chunk`'s bytes are not needed any more: the whole pages of an opened
  // pack that lie inside it leave resident memory, and read as zeros if touched again. For a
  // chunk that has been copied elsewhere, a texture mip once uploaded. Does nothing for a pack
  // made from_bytes or view.
  void release(uint32_t chunk) const;

 private:
  // validate()'s payload check: every coded chunk and every Indices chunk decoded.
  Status decode_payloads(unsigned jobs) const;
  struct Mapping;
  Pack() = default;
  static Result<Pack> validate(Pack pack, const ReadOptions& options);

  std::unique_ptr<Mapping> mapping_;  // owns the bytes (a mapping or a vector)
  std::span<const uint8_t> bytes_;
  FileHeader header_{};
  std::span<const ChunkEntry> toc_;
  std::span<const char> strings_;
  std::vector<std::vector<uint32_t>> mip_chunks_;  // [texture][face * mip_count + mip]
};

// Totals that `meadow-pack info` and tests report.
struct PackSummary {
  uint64_t file_bytes = 0;
  uint64_t stored_bytes = 0;  // payloads as stored
  uint64_t raw_bytes = 0;     // payloads decoded
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  uint64_t batches = 0;
  uint64_t meshes = 0;
  uint64_t materials = 0;
  uint64_t instances = 0;
  uint64_t textures = 0;
  uint64_t texture_bytes = 0;  // every mip of every face, decoded
  uint64_t lights = 0;
  uint64_t tour_points = 0;
  uint64_t paths = 0;
  uint64_t unknown_chunks = 0;  // optional chunks of kinds this version does not know
};
PackSummary summarize(const Pack& pack);

// How two packs differ, chunk by chunk. Chunks are matched by kind, params and their order
// among chunks with the same kind and params.
struct ChunkDiff {
  enum class Change { Same, Added, Removed, Changed };
  Change change;
  uint32_t kind;
  uint32_t param0;
  uint32_t param1;
  uint32_t ordinal;                    // among chunks with the same kind and params
  std::optional<uint32_t> a_chunk, b_chunk;  // TOC indices
  uint64_t a_stored = 0, b_stored = 0;
  uint64_t a_count = 0, b_count = 0;
};
std::vector<ChunkDiff> diff(const Pack& a, const Pack& b);

}  // namespace meadow::pack
