// The checks of the table of chunks and of the chunks as a whole: where each payload lies, its
// codec, stride and checksum, which kinds may repeat, the string table.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "meadow/pack/writer.h"  // hash_bytes
#include "validator.h"

namespace meadow::pack::detail {

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string kind_label(uint32_t kind) {
  if (const char* n = chunk_kind_name(kind)) return n;
  std::string s = "unknown kind ";
  for (int i = 0; i < 4; ++i) {
    char c = char(kind >> (8 * i));
    s += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  return s + " (" + hex(kind) + ")";
}

bool finite(const float* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

namespace {

uint32_t table_stride(uint32_t kind) {
  switch (ChunkKind(kind)) {
    case ChunkKind::VertexLayouts: return sizeof(VertexLayout);
    case ChunkKind::Batches: return sizeof(Batch);
    case ChunkKind::Meshes: return sizeof(Mesh);
    case ChunkKind::Materials: return sizeof(Material);
    case ChunkKind::Textures: return sizeof(Texture);
    case ChunkKind::Instances: return sizeof(Instance);
    case ChunkKind::Lights: return sizeof(Light);
    case ChunkKind::Tour: return sizeof(TourSample);
    case ChunkKind::Paths: return sizeof(AnimationPath);
    case ChunkKind::PathSamples: return sizeof(PathSample);
    case ChunkKind::Sky: return sizeof(Sky);
    case ChunkKind::Settings: return sizeof(SceneSettings);
    case ChunkKind::PackRefs: return sizeof(PackRef);
    case ChunkKind::CameraBounds: return sizeof(CameraBounds);
    case ChunkKind::GroundGrid: return sizeof(GroundGrid);
    case ChunkKind::GroundHeights: return sizeof(float);
    case ChunkKind::Emitters: return sizeof(Emitter);
    default: return 0;
  }
}

// Kinds a pack may hold many of; every other known kind appears at most once.
bool is_repeatable(uint32_t kind) {
  return kind == uint32_t(ChunkKind::Vertices) || kind == uint32_t(ChunkKind::Indices) ||
         kind == uint32_t(ChunkKind::TextureData);
}

}  // namespace

Status Validator::structure() {
  const uint64_t toc_end = h_.toc_offset + uint64_t(h_.toc_count) * sizeof(ChunkEntry);
  uint64_t last_end = toc_end;
  for (uint32_t i = 0; i < toc_.size(); ++i) {
    const ChunkEntry& e = toc_[i];
    const std::string what = "chunk " + kind_label(e.kind);
    if (e.codec > kCodecMax)
      return fail(ErrorKind::BadCodec, what + " has unknown codec " + std::to_string(e.codec),
                  i, entry_offset(i, offsetof(ChunkEntry, codec)));
    if (e.flags & ~kKnownChunkFlags)
      return fail(ErrorKind::BadEnum, what + " has unknown flags " + hex(e.flags), i,
                  entry_offset(i, offsetof(ChunkEntry, flags)));
    if (e.reserved != 0)
      return fail(ErrorKind::BadHeader, what + " has a non-zero reserved field", i,
                  entry_offset(i, offsetof(ChunkEntry, reserved)));
    if (e.offset % kPayloadAlignment != 0)
      return fail(ErrorKind::ChunkMisaligned,
                  what + " payload at " + hex(e.offset) + " is not 64-byte aligned", i,
                  entry_offset(i, offsetof(ChunkEntry, offset)));
    if (e.offset < toc_end || e.offset > h_.file_size ||
        e.stored_size > h_.file_size - e.offset)
      return fail(ErrorKind::ChunkOutOfBounds,
                  what + " payload [" + hex(e.offset) + ", +" + std::to_string(e.stored_size) +
                      ") lies outside the payload area [" + hex(toc_end) + ", " +
                      hex(h_.file_size) + ")",
                  i, entry_offset(i, offsetof(ChunkEntry, offset)));
    uint64_t product = 0;
    if (__builtin_mul_overflow(e.count, uint64_t(e.stride), &product))
      return fail(ErrorKind::CountOverflow,
                  what + " count " + std::to_string(e.count) + " times stride " +
                      std::to_string(e.stride) + " overflows",
                  i, entry_offset(i, offsetof(ChunkEntry, count)));
    if (product != e.raw_size)
      return fail(ErrorKind::BadStride,
                  what + " count times stride is " + std::to_string(product) +
                      " but its raw size is " + std::to_string(e.raw_size),
                  i, entry_offset(i, offsetof(ChunkEntry, raw_size)));
    if (e.codec == uint16_t(Codec::Raw) && e.stored_size != e.raw_size)
      return fail(ErrorKind::BadStride,
                  what + " is raw but stores " + std::to_string(e.stored_size) +
                      " bytes for a raw size of " + std::to_string(e.raw_size),
                  i, entry_offset(i, offsetof(ChunkEntry, stored_size)));
    if (e.codec != uint16_t(Codec::Raw) &&
        e.raw_size > e.stored_size * kMaxCodecExpansion + kMaxCodecExpansionSlack)
      return fail(ErrorKind::BadStride,
                  what + " claims " + std::to_string(e.raw_size) + " decoded bytes from " +
                      std::to_string(e.stored_size) + " stored, more than any codec yields",
                  i, entry_offset(i, offsetof(ChunkEntry, raw_size)));
    last_end = std::max(last_end, e.offset + e.stored_size);
  }

  std::vector<uint32_t> order(toc_.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return toc_[a].offset != toc_[b].offset ? toc_[a].offset < toc_[b].offset : a < b;
  });
  for (size_t k = 1; k < order.size(); ++k) {
    const ChunkEntry& prev = toc_[order[k - 1]];
    const ChunkEntry& cur = toc_[order[k]];
    if (prev.stored_size != 0 && cur.stored_size != 0 &&
        prev.offset + prev.stored_size > cur.offset)
      return fail(ErrorKind::ChunkOverlap,
                  "chunk " + kind_label(cur.kind) + " payload at " + hex(cur.offset) +
                      " overlaps chunk " + std::to_string(order[k - 1]) + " (" +
                      kind_label(prev.kind) + ")",
                  order[k], cur.offset);
  }

  if (last_end != h_.file_size)
    return fail(ErrorKind::TrailingData,
                std::to_string(h_.file_size - last_end) +
                    " bytes follow the last payload, which ends at " + hex(last_end),
                Error::kNoChunk, last_end);
  return {};
}

Status Validator::checksums() {
  for (uint32_t i = 0; i < toc_.size(); ++i) {
    const ChunkEntry& e = toc_[i];
    uint64_t got = hash_bytes(bytes_.subspan(e.offset, e.stored_size));
    if (got != e.checksum)
      return fail(ErrorKind::ChecksumMismatch,
                  "chunk " + kind_label(e.kind) + " checksum is " + hex(got) + ", expected " +
                      hex(e.checksum),
                  i, e.offset);
  }
  uint64_t got = content_hash(bytes_);
  if (got != h_.content_hash)
    return fail(ErrorKind::ContentHashMismatch,
                "content hash is " + hex(got) + ", header says " + hex(h_.content_hash),
                Error::kNoChunk, offsetof(FileHeader, content_hash));
  return {};
}

Status Validator::kinds() {
  for (uint32_t i = 0; i < toc_.size(); ++i) {
    const ChunkEntry& e = toc_[i];
    const std::string what = "chunk " + kind_label(e.kind);
    if (!chunk_kind_name(e.kind)) {
      if (e.flags & kChunkRequired)
        return fail(ErrorKind::UnknownRequiredChunk,
                    what + " is marked required but this reader does not know it", i,
                    entry_offset(i, offsetof(ChunkEntry, kind)));
      continue;
    }
    if (!is_repeatable(e.kind)) {
      auto [it, fresh] = first_.emplace(e.kind, i);
      if (!fresh)
        return fail(ErrorKind::DuplicateChunk,
                    what + " appears again; chunk " + std::to_string(it->second) +
                        " is the first",
                    i, entry_offset(i, offsetof(ChunkEntry, kind)));
    }
    const ChunkKind k = ChunkKind(e.kind);
    if (k == ChunkKind::Vertices) {
      if (e.codec != uint16_t(Codec::Raw) && e.codec != uint16_t(Codec::MeshoptVertex))
        return fail(ErrorKind::BadCodec, what + " cannot use codec " + codec_name(e.codec), i,
                    entry_offset(i, offsetof(ChunkEntry, codec)));
      if (e.stride == 0 || e.stride > kMaxVertexStride ||
          (e.codec == uint16_t(Codec::MeshoptVertex) && e.stride % 4 != 0))
        return fail(ErrorKind::BadStride,
                    what + " has vertex stride " + std::to_string(e.stride), i,
                    entry_offset(i, offsetof(ChunkEntry, stride)));
    } else if (k == ChunkKind::Indices) {
      if (e.codec != uint16_t(Codec::Raw) && e.codec != uint16_t(Codec::MeshoptIndex))
        return fail(ErrorKind::BadCodec, what + " cannot use codec " + codec_name(e.codec), i,
                    entry_offset(i, offsetof(ChunkEntry, codec)));
      if (e.stride != 2 && e.stride != 4)
        return fail(ErrorKind::BadStride,
                    what + " has index size " + std::to_string(e.stride) + ", not 2 or 4", i,
                    entry_offset(i, offsetof(ChunkEntry, stride)));
      if (e.count % 3 != 0)
        return fail(ErrorKind::BadValue,
                    what + " holds " + std::to_string(e.count) +
                        " indices, not a whole number of triangles",
                    i, entry_offset(i, offsetof(ChunkEntry, count)));
    } else {
      if (e.codec != uint16_t(Codec::Raw))
        return fail(ErrorKind::BadCodec, what + " must be raw, not " + codec_name(e.codec), i,
                    entry_offset(i, offsetof(ChunkEntry, codec)));
      uint32_t want = k == ChunkKind::Strings ? 1 : table_stride(e.kind);
      if (k != ChunkKind::TextureData && e.stride != want)
        return fail(ErrorKind::BadStride,
                    what + " has stride " + std::to_string(e.stride) + ", expected " +
                        std::to_string(want),
                    i, entry_offset(i, offsetof(ChunkEntry, stride)));
      if ((k == ChunkKind::Sky || k == ChunkKind::Settings || k == ChunkKind::CameraBounds ||
           k == ChunkKind::GroundGrid) &&
          e.count != 1)
        return fail(ErrorKind::BadValue, what + " must hold exactly one row", i,
                    entry_offset(i, offsetof(ChunkEntry, count)));
    }
  }
  return {};
}

Status Validator::strings(std::span<const char>& out) {
  auto c = chunk_of(ChunkKind::Strings);
  if (c == Error::kNoChunk) return {};
  const ChunkEntry& e = toc_[c];
  out = {reinterpret_cast<const char*>(bytes_.data() + e.offset), size_t(e.stored_size)};
  if (out.empty() || out.front() != '\0' || out.back() != '\0')
    return fail(ErrorKind::BadString,
                "string table must start and end with a NUL byte", c, e.offset);
  strings_ = out;
  return {};
}

}  // namespace meadow::pack::detail
