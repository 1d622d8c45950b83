// The pack reader's checks, private to the library: Pack::validate (reader.cpp) runs them in
// order. validate_chunks.cpp holds the checks of the header's table of chunks and of the chunks
// as a whole; validate_tables.cpp the row checks of each table kind.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "meadow/pack/error.h"
#include "meadow/pack/format.h"

namespace meadow::pack::detail {

// "0x..." for messages.
std::string hex(uint64_t v);
// A chunk kind's name, or "unknown kind ABCD (0x...)" for a kind this reader does not know.
std::string kind_label(uint32_t kind);
bool finite(const float* v, size_t n);

// Runs every check of the format over a Pack whose bytes are in place. Each check returns the
// first problem it finds, with the chunk and file offset where it is.
class Validator {
 public:
  Validator(const std::span<const uint8_t> bytes, const FileHeader& h,
            std::span<const ChunkEntry> toc)
      : bytes_(bytes), h_(h), toc_(toc) {}

  // Offsets, sizes, codecs and overlaps of the chunks; the file ends with the last payload.
  Status structure();
  Status checksums();
  // Kinds, codecs, strides and multiplicity; locates every known table.
  Status kinds();
  // The string table; `out` is set to it when there is one.
  Status strings(std::span<const char>& out);
  // Every table's rows and the references between tables and chunks.
  Status tables();

  std::vector<std::vector<uint32_t>> take_mips() { return std::move(mips_); }

 private:
  Error fail(ErrorKind kind, std::string message, int64_t chunk = Error::kNoChunk,
             uint64_t offset = 0) const {
    return Error{kind, std::move(message), chunk, offset};
  }

  uint64_t entry_offset(uint32_t i, size_t field) const {
    return h_.toc_offset + uint64_t(i) * sizeof(ChunkEntry) + field;
  }

  template <class T>
  std::span<const T> rows(ChunkKind k) const {
    auto it = first_.find(uint32_t(k));
    if (it == first_.end()) return {};
    const ChunkEntry& e = toc_[it->second];
    return {reinterpret_cast<const T*>(bytes_.data() + e.offset), size_t(e.count)};
  }
  int64_t chunk_of(ChunkKind k) const {
    auto it = first_.find(uint32_t(k));
    return it == first_.end() ? Error::kNoChunk : int64_t(it->second);
  }
  template <class T>
  uint64_t field_offset(ChunkKind k, size_t row, size_t field) const {
    return toc_[chunk_of(k)].offset + row * sizeof(T) + field;
  }

  // A reference must point at the first byte of a string: offset 0, or just after a NUL.
  bool string_ok(StringRef r) const {
    if (r.offset == 0) return true;
    return r.offset < strings_.size() && strings_[r.offset - 1] == '\0';
  }
  static bool bounds_ok(const Aabb& b) {
    return finite(b.min, 3) && finite(b.max, 3) && b.min[0] <= b.max[0] &&
           b.min[1] <= b.max[1] && b.min[2] <= b.max[2];
  }

  // The checks tables() runs, one per table kind (or per kind of reference between chunks), in
  // the order it runs them: a later one relies on what an earlier one has checked.
  Status check_vertex_layouts();
  Status check_geometry_chunks();  // Vertices' layouts, Indices' Vertices
  Status check_batches();
  Status check_meshes();
  Status check_materials();
  Status check_textures();
  Status check_texture_data();
  Status check_texture_mips_complete();
  Status check_instances();
  Status check_lights();
  Status check_emitters();
  Status check_tour();
  Status check_path_samples();
  Status check_paths();
  Status check_sky();
  Status check_settings();
  Status check_camera_bounds();
  Status check_ground();
  Status check_ground_heights(const GroundGrid& g);
  Status check_pack_refs();

  std::span<const uint8_t> bytes_;
  const FileHeader& h_;
  std::span<const ChunkEntry> toc_;
  std::span<const char> strings_;
  std::map<uint32_t, uint32_t> first_;
  std::vector<std::vector<uint32_t>> mips_;
};

}  // namespace meadow::pack::detail
