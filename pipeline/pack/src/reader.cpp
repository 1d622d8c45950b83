#include "meadow/pack/reader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <meshoptimizer.h>
#include <numeric>
#include <string>

#include "meadow/pack/writer.h"  // hash_bytes

namespace meadow::pack {

struct Pack::Mapping {
  void* addr = nullptr;
  size_t length = 0;
  std::vector<uint8_t> owned;
  ~Mapping() {
    if (addr) ::munmap(addr, length);
  }
};

Pack::Pack(Pack&&) noexcept = default;
Pack& Pack::operator=(Pack&&) noexcept = default;
Pack::~Pack() = default;

namespace {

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
    default: return 0;
  }
}

// Kinds a pack may hold many of; every other known kind appears at most once.
bool is_repeatable(uint32_t kind) {
  return kind == uint32_t(ChunkKind::Vertices) || kind == uint32_t(ChunkKind::Indices) ||
         kind == uint32_t(ChunkKind::TextureData);
}

uint32_t max_mips(uint32_t w, uint32_t h) {
  uint32_t m = std::max(w, h), n = 1;
  while (m > 1) {
    m >>= 1;
    ++n;
  }
  return n;
}

// Runs every check of the format over a Pack whose bytes are in place. Each check returns the
// first problem it finds, with the chunk and file offset where it is.
class Validator {
 public:
  Validator(const std::span<const uint8_t> bytes, const FileHeader& h,
            std::span<const ChunkEntry> toc)
      : bytes_(bytes), h_(h), toc_(toc) {}

  Error fail(ErrorKind kind, std::string message, int64_t chunk = Error::kNoChunk,
             uint64_t offset = 0) const {
    return Error{kind, std::move(message), chunk, offset};
  }

  uint64_t entry_offset(uint32_t i, size_t field) const {
    return h_.toc_offset + uint64_t(i) * sizeof(ChunkEntry) + field;
  }

  Status structure() {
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

  Status checksums() {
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

  // Kinds, codecs, strides and multiplicity; locates every known table.
  Status kinds() {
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

  Status strings(std::span<const char>& out) {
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

  // A reference must point at the first byte of a string: offset 0, or just after a NUL.
  bool string_ok(StringRef r) const {
    if (r.offset == 0) return true;
    return r.offset < strings_.size() && strings_[r.offset - 1] == '\0';
  }

#define MEADOW_CHECK(cond, kind, T, K, row, field, msg)                                       \
  do {                                                                                       \
    if (!(cond))                                                                             \
      return fail(ErrorKind::kind, std::string(chunk_kind_name(uint32_t(K))) + " row " +     \
                                       std::to_string(row) + ": " + (msg),                    \
                  chunk_of(K), field_offset<T>(K, row, offsetof(T, field)));                  \
  } while (0)

  Status tables() {
    const auto layouts = rows<VertexLayout>(ChunkKind::VertexLayouts);
    for (size_t r = 0; r < layouts.size(); ++r) {
      const VertexLayout& l = layouts[r];
      constexpr auto K = ChunkKind::VertexLayouts;
      MEADOW_CHECK(l.stride > 0 && l.stride <= kMaxVertexStride, BadStride, VertexLayout, K, r,
                   stride, "vertex stride " + std::to_string(l.stride));
      MEADOW_CHECK(l.attribute_count >= 1 && l.attribute_count <= kMaxVertexAttributes, BadValue,
                   VertexLayout, K, r, attribute_count,
                   std::to_string(l.attribute_count) + " attributes");
      uint32_t seen = 0;
      for (uint32_t a = 0; a < kMaxVertexAttributes; ++a) {
        const VertexAttribute& at = l.attributes[a];
        if (a >= l.attribute_count) {
          MEADOW_CHECK(at.semantic == 0 && at.format == 0 && at.offset == 0, BadValue,
                       VertexLayout, K, r, attributes, "unused attribute slot is not zero");
          continue;
        }
        MEADOW_CHECK(at.semantic <= kSemanticMax, BadEnum, VertexLayout, K, r, attributes,
                     "unknown attribute semantic " + std::to_string(at.semantic));
        MEADOW_CHECK(at.format <= kAttributeFormatMax, BadEnum, VertexLayout, K, r, attributes,
                     "unknown attribute format " + std::to_string(at.format));
        MEADOW_CHECK(!(seen & (1u << at.semantic)), BadValue, VertexLayout, K, r, attributes,
                     "attribute semantic " + std::to_string(at.semantic) + " appears twice");
        seen |= 1u << at.semantic;
        MEADOW_CHECK(at.offset + attribute_format_size(AttributeFormat(at.format)) <= l.stride,
                     BadValue, VertexLayout, K, r, attributes,
                     "attribute at offset " + std::to_string(at.offset) +
                         " runs past the vertex stride");
      }
      MEADOW_CHECK(seen & (1u << uint8_t(Semantic::Position)), BadValue, VertexLayout, K, r,
                   attributes, "layout has no position attribute");
    }

    // Vertices and indices refer to layouts and to each other.
    for (uint32_t i = 0; i < toc_.size(); ++i) {
      const ChunkEntry& e = toc_[i];
      if (e.kind == uint32_t(ChunkKind::Vertices)) {
        if (e.param0 >= layouts.size())
          return fail(ErrorKind::BadReference,
                      "Vertices chunk refers to vertex layout " + std::to_string(e.param0) +
                          " of " + std::to_string(layouts.size()),
                      i, entry_offset(i, offsetof(ChunkEntry, param0)));
        if (layouts[e.param0].stride != e.stride)
          return fail(ErrorKind::BadStride,
                      "Vertices chunk stride " + std::to_string(e.stride) +
                          " differs from its layout's " +
                          std::to_string(layouts[e.param0].stride),
                      i, entry_offset(i, offsetof(ChunkEntry, stride)));
      } else if (e.kind == uint32_t(ChunkKind::Indices)) {
        if (e.param0 >= toc_.size() || toc_[e.param0].kind != uint32_t(ChunkKind::Vertices))
          return fail(ErrorKind::BadReference,
                      "Indices chunk refers to chunk " + std::to_string(e.param0) +
                          ", which is not a Vertices chunk",
                      i, entry_offset(i, offsetof(ChunkEntry, param0)));
      }
    }

    const auto textures = rows<Texture>(ChunkKind::Textures);
    const auto materials = rows<Material>(ChunkKind::Materials);
    const auto batches = rows<Batch>(ChunkKind::Batches);
    const auto meshes = rows<Mesh>(ChunkKind::Meshes);

    for (size_t r = 0; r < batches.size(); ++r) {
      const Batch& b = batches[r];
      constexpr auto K = ChunkKind::Batches;
      MEADOW_CHECK(b.index_chunk < toc_.size() &&
                       toc_[b.index_chunk].kind == uint32_t(ChunkKind::Indices),
                   BadReference, Batch, K, r, index_chunk,
                   "index chunk " + std::to_string(b.index_chunk) + " is not an Indices chunk");
      const uint64_t n = toc_[b.index_chunk].count;
      MEADOW_CHECK(uint64_t(b.first_index) + b.index_count <= n, BadReference, Batch, K, r,
                   index_count,
                   "index range [" + std::to_string(b.first_index) + ", +" +
                       std::to_string(b.index_count) + ") exceeds the chunk's " +
                       std::to_string(n) + " indices");
      MEADOW_CHECK(b.first_index % 3 == 0 && b.index_count % 3 == 0, BadValue, Batch, K, r,
                   first_index, "index range does not cover whole triangles");
      MEADOW_CHECK(b.material < materials.size(), BadReference, Batch, K, r, material,
                   "material " + std::to_string(b.material) + " of " +
                       std::to_string(materials.size()));
      MEADOW_CHECK(b.lod < kMaxLods, BadValue, Batch, K, r, lod,
                   "LOD " + std::to_string(b.lod));
      MEADOW_CHECK(finite(&b.lod_error, 1) && b.lod_error >= 0, BadValue, Batch, K, r, lod_error,
                   "LOD error is negative or not finite");
      MEADOW_CHECK(bounds_ok(b.bounds), BadValue, Batch, K, r, bounds,
                   "bounds are empty or not finite");
      MEADOW_CHECK(finite(b.quant_offset, 3) && finite(b.quant_scale, 3) &&
                       finite(b.uv_offset, 2) && finite(b.uv_scale, 2),
                   BadValue, Batch, K, r, quant_offset, "quantization is not finite");
      MEADOW_CHECK(b.base_vertex < toc_[toc_[b.index_chunk].param0].count || b.index_count == 0,
                   BadReference, Batch, K, r, base_vertex,
                   "base vertex " + std::to_string(b.base_vertex) + " is past the vertex chunk");
      MEADOW_CHECK(b.reserved == 0, BadValue, Batch, K, r, reserved,
                   "reserved field is not zero");
    }

    for (size_t r = 0; r < meshes.size(); ++r) {
      const Mesh& m = meshes[r];
      constexpr auto K = ChunkKind::Meshes;
      MEADOW_CHECK(string_ok(m.name), BadString, Mesh, K, r, name, "name is not a string");
      MEADOW_CHECK(uint64_t(m.first_batch) + m.batch_count <= batches.size() && m.batch_count > 0,
                   BadReference, Mesh, K, r, first_batch,
                   "batch range [" + std::to_string(m.first_batch) + ", +" +
                       std::to_string(m.batch_count) + ") of " + std::to_string(batches.size()));
      MEADOW_CHECK(m.lod_count >= 1 && m.lod_count <= kMaxLods, BadValue, Mesh, K, r, lod_count,
                   std::to_string(m.lod_count) + " LODs");
      bool lods_ok = true;
      for (uint32_t k = m.first_batch; k < m.first_batch + m.batch_count; ++k) {
        if (batches[k].lod >= m.lod_count || (k > m.first_batch && batches[k].lod < batches[k - 1].lod))
          lods_ok = false;
      }
      MEADOW_CHECK(lods_ok, BadValue, Mesh, K, r, lod_count,
                   "batch LODs are not ascending within the mesh's LOD count");
      MEADOW_CHECK(bounds_ok(m.bounds), BadValue, Mesh, K, r, bounds,
                   "bounds are empty or not finite");
    }

    for (size_t r = 0; r < materials.size(); ++r) {
      const Material& m = materials[r];
      constexpr auto K = ChunkKind::Materials;
      MEADOW_CHECK(string_ok(m.name), BadString, Material, K, r, name, "name is not a string");
      for (uint32_t t : {m.base_color_texture, m.normal_texture, m.specular_texture})
        MEADOW_CHECK(t == kNone || t < textures.size(), BadReference, Material, K, r,
                     base_color_texture,
                     "texture " + std::to_string(t) + " of " + std::to_string(textures.size()));
      MEADOW_CHECK(m.alpha_mode <= kAlphaModeMax, BadEnum, Material, K, r, alpha_mode,
                   "unknown alpha mode " + std::to_string(m.alpha_mode));
      MEADOW_CHECK(!(m.flags & ~kKnownMaterialFlags), BadEnum, Material, K, r, flags,
                   "unknown flags " + hex(m.flags));
      MEADOW_CHECK(finite(m.base_color, 4) && finite(m.emissive, 3) &&
                       finite(&m.specular_strength, 3),
                   BadValue, Material, K, r, base_color, "a factor is not finite");
      MEADOW_CHECK(m.alpha_cutoff >= 0 && m.alpha_cutoff <= 1, BadValue, Material, K, r,
                   alpha_cutoff, "alpha cutoff outside [0, 1]");
      MEADOW_CHECK(m.reserved0 == 0 && m.reserved1 == 0, BadValue, Material, K, r, reserved0,
                   "reserved field is not zero");
    }

    mips_.assign(textures.size(), {});
    for (size_t r = 0; r < textures.size(); ++r) {
      const Texture& t = textures[r];
      constexpr auto K = ChunkKind::Textures;
      MEADOW_CHECK(string_ok(t.name), BadString, Texture, K, r, name, "name is not a string");
      MEADOW_CHECK(t.format <= kTextureFormatMax, BadEnum, Texture, K, r, format,
                   "unknown texture format " + std::to_string(t.format));
      MEADOW_CHECK(!(t.flags & ~kKnownTextureFlags), BadEnum, Texture, K, r, flags,
                   "unknown flags " + hex(t.flags));
      MEADOW_CHECK(t.width >= 1 && t.width <= kMaxTextureSize && t.height >= 1 &&
                       t.height <= kMaxTextureSize,
                   BadValue, Texture, K, r, width,
                   "size " + std::to_string(t.width) + "x" + std::to_string(t.height));
      const bool cube = t.flags & kTextureCubemap;
      MEADOW_CHECK(t.face_count == (cube ? kCubeFaces : 1u), BadValue, Texture, K, r, face_count,
                   std::to_string(t.face_count) + " faces");
      MEADOW_CHECK(!cube || t.width == t.height, BadValue, Texture, K, r, width,
                   "cubemap faces are not square");
      MEADOW_CHECK(t.mip_count >= 1 && t.mip_count <= max_mips(t.width, t.height), BadValue,
                   Texture, K, r, mip_count, std::to_string(t.mip_count) + " mips");
      const TextureFormat tf = TextureFormat(t.format);
      MEADOW_CHECK(!(t.flags & kTextureSrgb) || tf == TextureFormat::RGBA8 || tf == TextureFormat::BC1 ||
                       tf == TextureFormat::BC3,
                   BadValue, Texture, K, r, flags, std::string(texture_format_name(t.format)) + " has no sRGB form");
      MEADOW_CHECK(t.reserved == 0, BadValue, Texture, K, r, reserved,
                   "reserved field is not zero");
      mips_[r].assign(size_t(t.face_count) * t.mip_count, kNone);
    }
    for (uint32_t i = 0; i < toc_.size(); ++i) {
      const ChunkEntry& e = toc_[i];
      if (e.kind != uint32_t(ChunkKind::TextureData)) continue;
      const uint32_t face = e.param1 >> 16, mip = e.param1 & 0xFFFF;
      if (e.param0 >= textures.size())
        return fail(ErrorKind::BadReference,
                    "TextureData chunk refers to texture " + std::to_string(e.param0) + " of " +
                        std::to_string(textures.size()),
                    i, entry_offset(i, offsetof(ChunkEntry, param0)));
      const Texture& t = textures[e.param0];
      if (face >= t.face_count || mip >= t.mip_count)
        return fail(ErrorKind::BadReference,
                    "TextureData chunk holds face " + std::to_string(face) + " mip " +
                        std::to_string(mip) + " of a texture with " +
                        std::to_string(t.face_count) + " faces and " +
                        std::to_string(t.mip_count) + " mips",
                    i, entry_offset(i, offsetof(ChunkEntry, param1)));
      const TextureFormat format = TextureFormat(t.format);
      const uint32_t block = texture_block_bytes(format);
      const uint64_t blocks = mip_blocks(format, t.width, t.height, mip);
      const char* unit = texture_format_compressed(format) ? " blocks" : " texels";
      if (e.stride != block || e.count != blocks)
        return fail(ErrorKind::BadStride,
                    "TextureData for texture " + std::to_string(e.param0) + " mip " +
                        std::to_string(mip) + " holds " + std::to_string(e.count) + unit + " of " +
                        std::to_string(e.stride) + " bytes, expected " + std::to_string(blocks) +
                        " of " + std::to_string(block),
                    i, entry_offset(i, offsetof(ChunkEntry, count)));
      uint32_t& slot = mips_[e.param0][size_t(face) * t.mip_count + mip];
      if (slot != kNone)
        return fail(ErrorKind::DuplicateChunk,
                    "texture " + std::to_string(e.param0) + " face " + std::to_string(face) +
                        " mip " + std::to_string(mip) + " is stored twice",
                    i, entry_offset(i, offsetof(ChunkEntry, param1)));
      slot = i;
    }
    for (size_t r = 0; r < mips_.size(); ++r)
      for (size_t s = 0; s < mips_[r].size(); ++s)
        if (mips_[r][s] == kNone) {
          const uint32_t mc = textures[r].mip_count;
          return fail(ErrorKind::MissingData,
                      "texture " + std::to_string(r) + " has no data for face " +
                          std::to_string(s / mc) + " mip " + std::to_string(s % mc),
                      chunk_of(ChunkKind::Textures),
                      field_offset<Texture>(ChunkKind::Textures, r, 0));
        }

    const auto instances = rows<Instance>(ChunkKind::Instances);
    for (size_t r = 0; r < instances.size(); ++r) {
      const Instance& in = instances[r];
      constexpr auto K = ChunkKind::Instances;
      MEADOW_CHECK(in.mesh < meshes.size(), BadReference, Instance, K, r, mesh,
                   "mesh " + std::to_string(in.mesh) + " of " + std::to_string(meshes.size()));
      MEADOW_CHECK(in.reserved == 0, BadValue, Instance, K, r, reserved,
                   "reserved field is not zero");
      MEADOW_CHECK(finite(in.transform, 12) && finite(in.params, 4), BadValue, Instance, K, r,
                   transform, "transform or parameters not finite");
      MEADOW_CHECK(bounds_ok(in.bounds), BadValue, Instance, K, r, bounds,
                   "bounds are empty or not finite");
    }

    const auto lights = rows<Light>(ChunkKind::Lights);
    for (size_t r = 0; r < lights.size(); ++r) {
      const Light& l = lights[r];
      constexpr auto K = ChunkKind::Lights;
      MEADOW_CHECK(string_ok(l.name), BadString, Light, K, r, name, "name is not a string");
      MEADOW_CHECK(l.type <= kLightTypeMax, BadEnum, Light, K, r, type,
                   "unknown light type " + std::to_string(l.type));
      MEADOW_CHECK(finite(l.color, 3) && finite(&l.intensity, 1) && finite(l.position, 3) &&
                       finite(&l.range, 1) && finite(l.direction, 3) && finite(&l.inner_cone, 2),
                   BadValue, Light, K, r, color, "a value is not finite");
      MEADOW_CHECK(l.type == uint8_t(LightType::Directional) || l.range > 0, BadValue, Light, K,
                   r, range, "a point or spot light needs a positive range");
      MEADOW_CHECK((l.flags & ~kLightFlagsKnown) == 0, BadValue, Light, K, r, flags,
                   "unknown light flags " + std::to_string(l.flags & ~kLightFlagsKnown));
      MEADOW_CHECK(l.reserved1 == 0 && l.reserved2[0] == 0 && l.reserved2[1] == 0 && l.reserved2[2] == 0,
                   BadValue, Light, K, r, reserved1, "reserved field is not zero");
    }

    const auto tour = rows<TourSample>(ChunkKind::Tour);
    for (size_t r = 0; r < tour.size(); ++r) {
      const TourSample& s = tour[r];
      constexpr auto K = ChunkKind::Tour;
      MEADOW_CHECK(finite(s.position, 4) && finite(s.target, 4), BadValue, TourSample, K, r,
                   position, "a value is not finite");
      MEADOW_CHECK(r == 0 || (s.arc_length >= tour[r - 1].arc_length &&
                              s.time >= tour[r - 1].time),
                   BadValue, TourSample, K, r, arc_length,
                   "arc length or time decreases");
    }

    const auto samples = rows<PathSample>(ChunkKind::PathSamples);
    for (size_t r = 0; r < samples.size(); ++r) {
      MEADOW_CHECK(finite(samples[r].position, 7) && samples[r].reserved == 0, BadValue,
                   PathSample, ChunkKind::PathSamples, r, position,
                   "a value is not finite or reserved is not zero");
    }
    const auto paths = rows<AnimationPath>(ChunkKind::Paths);
    for (size_t r = 0; r < paths.size(); ++r) {
      const AnimationPath& p = paths[r];
      constexpr auto K = ChunkKind::Paths;
      MEADOW_CHECK(string_ok(p.name), BadString, AnimationPath, K, r, name,
                   "name is not a string");
      MEADOW_CHECK(uint64_t(p.first_sample) + p.sample_count <= samples.size() &&
                       p.sample_count > 0,
                   BadReference, AnimationPath, K, r, first_sample,
                   "sample range [" + std::to_string(p.first_sample) + ", +" +
                       std::to_string(p.sample_count) + ") of " + std::to_string(samples.size()));
      MEADOW_CHECK(std::isfinite(p.sample_rate) && p.sample_rate > 0, BadValue, AnimationPath, K,
                   r, sample_rate, "sample rate is not positive");
      MEADOW_CHECK(!(p.flags & ~kKnownPathFlags), BadEnum, AnimationPath, K, r, flags,
                   "unknown flags " + hex(p.flags));
      MEADOW_CHECK(p.mesh == kNone || p.mesh < meshes.size(), BadReference, AnimationPath, K, r,
                   mesh, "mesh " + std::to_string(p.mesh) + " of " + std::to_string(meshes.size()));
      MEADOW_CHECK(p.reserved[0] == 0 && p.reserved[1] == 0, BadValue, AnimationPath, K, r,
                   reserved, "reserved field is not zero");
    }

    if (auto sky = rows<Sky>(ChunkKind::Sky); !sky.empty()) {
      const Sky& s = sky[0];
      constexpr auto K = ChunkKind::Sky;
      for (uint32_t t : {s.day_cubemap, s.night_cubemap})
        MEADOW_CHECK(t == kNone || (t < textures.size() && (textures[t].flags & kTextureCubemap)),
                     BadReference, Sky, K, 0, day_cubemap,
                     "texture " + std::to_string(t) + " is not a cubemap of this pack");
      MEADOW_CHECK(finite(s.day_ambient, 9) && s.reserved == 0, BadValue, Sky, K, 0, day_ambient,
                   "a value is not finite or reserved is not zero");
    }

    if (auto set = rows<SceneSettings>(ChunkKind::Settings); !set.empty()) {
      const SceneSettings& s = set[0];
      constexpr auto K = ChunkKind::Settings;
      MEADOW_CHECK(finite(s.camera_position, 15) && finite(&s.rain_speed, 3), BadValue,
                   SceneSettings, K, 0, camera_position, "a value is not finite");
      MEADOW_CHECK(s.fov_y_degrees > 0 && s.fov_y_degrees < 180, BadValue, SceneSettings, K, 0,
                   fov_y_degrees, "field of view outside (0, 180) degrees");
      MEADOW_CHECK(s.near_plane > 0 && s.far_plane > s.near_plane, BadValue, SceneSettings, K, 0,
                   near_plane, "near and far planes are not 0 < near < far");
      MEADOW_CHECK(std::isfinite(s.haze_distance) && s.haze_distance >= 0, BadValue, SceneSettings, K, 0, haze_distance,
                   "haze distance is not a finite number of metres >= 0");
      bool zero = true;
      for (uint32_t v : s.reserved) zero &= v == 0;
      MEADOW_CHECK(zero, BadValue, SceneSettings, K, 0, reserved, "reserved field is not zero");
    }

    if (auto cam = rows<CameraBounds>(ChunkKind::CameraBounds); !cam.empty()) {
      const CameraBounds& c = cam[0];
      constexpr auto K = ChunkKind::CameraBounds;
      MEADOW_CHECK(!(c.flags & ~kKnownCameraFlags), BadEnum, CameraBounds, K, 0, flags,
                   "unknown flags " + hex(c.flags));
      MEADOW_CHECK(finite(c.min, 3) && finite(c.max, 3), BadValue, CameraBounds, K, 0, min,
                   "a bound is not finite");
      const bool box = c.flags & kCameraBox;
      MEADOW_CHECK(!box || (c.min[0] <= c.max[0] && c.min[1] <= c.max[1] && c.min[2] <= c.max[2]),
                   BadValue, CameraBounds, K, 0, min, "the box's min is above its max");
      MEADOW_CHECK(box || (c.min[0] == 0 && c.min[1] == 0 && c.min[2] == 0 && c.max[0] == 0 &&
                           c.max[1] == 0 && c.max[2] == 0),
                   BadValue, CameraBounds, K, 0, min, "a box without the box flag");
      MEADOW_CHECK(std::isfinite(c.clearance) && c.clearance >= 0, BadValue, CameraBounds, K, 0,
                   clearance, "clearance is negative or not finite");
    }

    {
      const auto grid = rows<GroundGrid>(ChunkKind::GroundGrid);
      const int64_t hc = chunk_of(ChunkKind::GroundHeights);
      if (grid.empty() != (hc == Error::kNoChunk))
        return fail(ErrorKind::MissingData,
                    grid.empty() ? "GroundHeights chunk without a GroundGrid"
                                 : "GroundGrid without its GroundHeights chunk",
                    grid.empty() ? hc : chunk_of(ChunkKind::GroundGrid),
                    grid.empty() ? toc_[hc].offset : toc_[chunk_of(ChunkKind::GroundGrid)].offset);
      if (!grid.empty()) {
        const GroundGrid& g = grid[0];
        constexpr auto K = ChunkKind::GroundGrid;
        MEADOW_CHECK(g.columns >= 2 && g.columns <= kMaxGroundSamples && g.rows >= 2 &&
                         g.rows <= kMaxGroundSamples,
                     BadValue, GroundGrid, K, 0, columns,
                     std::to_string(g.columns) + "x" + std::to_string(g.rows) +
                         " samples (2 to " + std::to_string(kMaxGroundSamples) + " a side)");
        // The far corner must be finite too: origin + cell_size * (samples - 1).
        const float far_x = g.origin[0] + g.cell_size * float(g.columns - 1);
        const float far_z = g.origin[1] + g.cell_size * float(g.rows - 1);
        MEADOW_CHECK(finite(g.origin, 2) && std::isfinite(g.cell_size) && g.cell_size > 0 &&
                         std::isfinite(far_x) && std::isfinite(far_z),
                     BadValue, GroundGrid, K, 0, origin, "origin or cell size is not finite and positive");
        MEADOW_CHECK(std::isfinite(g.min_height) && std::isfinite(g.max_height) &&
                         g.min_height <= g.max_height,
                     BadValue, GroundGrid, K, 0, min_height, "height range is not finite and ordered");
        MEADOW_CHECK(g.reserved == 0, BadValue, GroundGrid, K, 0, reserved, "reserved field is not zero");
        const ChunkEntry& e = toc_[hc];
        if (e.count != uint64_t(g.columns) * g.rows)
          return fail(ErrorKind::BadStride,
                      "GroundHeights holds " + std::to_string(e.count) + " samples, its grid " +
                          std::to_string(uint64_t(g.columns) * g.rows),
                      hc, entry_offset(uint32_t(hc), offsetof(ChunkEntry, count)));
        const uint8_t* p = bytes_.data() + e.offset;
        for (uint64_t i = 0; i < e.count; ++i) {
          float h;
          std::memcpy(&h, p + 4 * i, 4);
          if (h == kNoGround) continue;
          if (!(std::isfinite(h) && h >= g.min_height && h <= g.max_height))
            return fail(ErrorKind::BadValue,
                        "GroundHeights sample " + std::to_string(i) +
                            " is neither a height within the grid's range nor 'no ground'",
                        hc, e.offset + 4 * i);
        }
      }
    }

    const auto refs = rows<PackRef>(ChunkKind::PackRefs);
    for (size_t r = 0; r < refs.size(); ++r) {
      const PackRef& p = refs[r];
      constexpr auto K = ChunkKind::PackRefs;
      MEADOW_CHECK(string_ok(p.file) && p.file.offset != 0, BadString, PackRef, K, r, file,
                   "file name is missing");
      // A file beside the scene pack, by its plain name: no folder, no way out of the folder.
      const std::string_view name(strings_.data() + p.file.offset);
      MEADOW_CHECK(name.find('/') == std::string_view::npos && name != "." && name != "..", BadString,
                   PackRef, K, r, file, "file name '" + std::string(name) + "' is not a plain file name");
      MEADOW_CHECK(p.kind >= kPackKindMin && p.kind <= kPackKindMax, BadEnum, PackRef, K, r,
                   kind, "unknown pack kind " + std::to_string(p.kind));
      MEADOW_CHECK(p.reserved0 == 0, BadValue, PackRef, K, r, reserved0,
                   "reserved field is not zero");
    }
    return {};
  }
#undef MEADOW_CHECK

  std::vector<std::vector<uint32_t>> take_mips() { return std::move(mips_); }

 private:
  static bool bounds_ok(const Aabb& b) {
    return finite(b.min, 3) && finite(b.max, 3) && b.min[0] <= b.max[0] &&
           b.min[1] <= b.max[1] && b.min[2] <= b.max[2];
  }

  std::span<const uint8_t> bytes_;
  const FileHeader& h_;
  std::span<const ChunkEntry> toc_;
  std::span<const char> strings_;
  std::map<uint32_t, uint32_t> first_;
  std::vector<std::vector<uint32_t>> mips_;
};

Status check_header(std::span<const uint8_t> bytes, FileHeader& h) {
  if (bytes.size() < sizeof(FileHeader))
    return Error{ErrorKind::Truncated,
                 "file is " + std::to_string(bytes.size()) + " bytes, shorter than the " +
                     std::to_string(sizeof(FileHeader)) + "-byte header",
                 Error::kNoChunk, bytes.size()};
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    return Error{ErrorKind::BadMagic, "not a Meadow pack (bad magic)", Error::kNoChunk, 0};
  if (h.version != kFormatVersion)
    return Error{ErrorKind::UnsupportedVersion,
                 "format version " + std::to_string(h.version) + " is not supported (this reader " +
                     "reads version " + std::to_string(kFormatVersion) + "): " +
                     (h.version < kFormatVersion ? "cook it again with this meadow-cook"
                                                 : "it is newer: use the meadow-cook and meadow-view that made it"),
                 Error::kNoChunk, offsetof(FileHeader, version)};
  if (h.header_size != sizeof(FileHeader) || h.toc_entry_size != sizeof(ChunkEntry) ||
      h.toc_offset != sizeof(FileHeader))
    return Error{ErrorKind::BadHeader, "header, TOC entry size or TOC offset is not this version's",
                 Error::kNoChunk, offsetof(FileHeader, header_size)};
  if (h.kind < kPackKindMin || h.kind > kPackKindMax)
    return Error{ErrorKind::BadEnum, "unknown pack kind " + std::to_string(h.kind),
                 Error::kNoChunk, offsetof(FileHeader, kind)};
  if (h.required_flags & ~kKnownRequiredFlags)
    return Error{ErrorKind::UnknownRequiredFlag,
                 "required flags " + hex(h.required_flags & ~kKnownRequiredFlags) +
                     " are not known to this reader",
                 Error::kNoChunk, offsetof(FileHeader, required_flags)};
  if (h.reserved != 0)
    return Error{ErrorKind::BadHeader, "reserved header field is not zero", Error::kNoChunk,
                 offsetof(FileHeader, reserved)};
  if (bytes.size() < h.file_size)
    return Error{ErrorKind::Truncated,
                 "file is " + std::to_string(bytes.size()) + " bytes but its header declares " +
                     std::to_string(h.file_size),
                 Error::kNoChunk, bytes.size()};
  if (bytes.size() > h.file_size)
    return Error{ErrorKind::TrailingData,
                 std::to_string(bytes.size() - h.file_size) +
                     " bytes follow the end its header declares (" + std::to_string(h.file_size) +
                     ")",
                 Error::kNoChunk, h.file_size};
  if (h.toc_count > kMaxChunks)
    return Error{ErrorKind::TocOutOfBounds,
                 std::to_string(h.toc_count) + " chunks exceed the limit of " +
                     std::to_string(kMaxChunks),
                 Error::kNoChunk, offsetof(FileHeader, toc_count)};
  if (h.toc_offset + uint64_t(h.toc_count) * sizeof(ChunkEntry) > h.file_size)
    return Error{ErrorKind::TocOutOfBounds,
                 "table of " + std::to_string(h.toc_count) + " chunks runs past the end of the file",
                 Error::kNoChunk, offsetof(FileHeader, toc_count)};
  return {};
}

}  // namespace

Result<Pack> Pack::validate(Pack pack, const ReadOptions& options) {
  FileHeader h;
  if (Status s = check_header(pack.bytes_, h); !s) return s.error();
  pack.header_ = h;
  pack.toc_ = {reinterpret_cast<const ChunkEntry*>(pack.bytes_.data() + h.toc_offset),
               h.toc_count};

  Validator v(pack.bytes_, pack.header_, pack.toc_);
  if (Status s = v.structure(); !s) return s.error();
  if (options.verify_checksums)
    if (Status s = v.checksums(); !s) return s.error();
  if (Status s = v.kinds(); !s) return s.error();
  if (Status s = v.strings(pack.strings_); !s) return s.error();
  if (Status s = v.tables(); !s) return s.error();
  pack.mip_chunks_ = v.take_mips();

  if (options.verify_payloads) {
    std::vector<uint8_t> scratch;
    for (uint32_t i = 0; i < pack.toc_.size(); ++i) {
      const ChunkEntry& e = pack.toc_[i];
      const bool coded = e.codec != uint16_t(Codec::Raw);
      if (!coded && e.kind != uint32_t(ChunkKind::Indices)) continue;
      scratch.resize(e.raw_size);
      if (Status s = pack.decode(i, scratch); !s) return s.error();
    }
  }
  return pack;
}

Result<Pack> Pack::open(const std::filesystem::path& path, const ReadOptions& options) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Error{ErrorKind::Io, std::string("cannot open: ") + std::strerror(errno)};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    int err = errno;
    ::close(fd);
    return Error{ErrorKind::Io, std::string("cannot stat: ") + std::strerror(err)};
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return Error{ErrorKind::Io, "not a regular file"};
  }
  Pack pack;
  pack.mapping_ = std::make_unique<Mapping>();
  // Read into memory of our own rather than mapped from the file: a mapping outlives the
  // file's bytes, so a pack cut short in place (a `cp` over it) would fault whoever touches it
  // next (SIGBUS), a GL driver's thread included. A file that shrinks while it is read is an
  // error here instead.
  const size_t size = size_t(st.st_size);
  if (size > 0) {
    void* addr = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (addr == MAP_FAILED) {
      int err = errno;
      ::close(fd);
      return Error{ErrorKind::Io, std::string("cannot allocate ") + std::to_string(size) + " bytes: " + std::strerror(err)};
    }
    pack.mapping_->addr = addr;
    pack.mapping_->length = size;
    size_t done = 0;
    while (done < size) {
      const ssize_t n = ::pread(fd, static_cast<uint8_t*>(addr) + done, size - done, off_t(done));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        int err = errno;
        ::close(fd);
        return Error{ErrorKind::Io, std::string("cannot read: ") + std::strerror(err)};
      }
      if (n == 0) {
        ::close(fd);
        return Error{ErrorKind::Truncated, "the file was cut short while it was read (" + std::to_string(done) + " of " +
                                               std::to_string(size) + " bytes)"};
      }
      done += size_t(n);
    }
    ::mprotect(addr, size, PROT_READ);  // the pack is read-only from here on
    pack.bytes_ = {static_cast<const uint8_t*>(addr), size};
  }
  ::close(fd);
  return validate(std::move(pack), options);
}

Result<Pack> Pack::from_bytes(std::vector<uint8_t> bytes, const ReadOptions& options) {
  Pack pack;
  pack.mapping_ = std::make_unique<Mapping>();
  pack.mapping_->owned = std::move(bytes);
  pack.bytes_ = pack.mapping_->owned;
  return validate(std::move(pack), options);
}

Result<Pack> Pack::view(std::span<const uint8_t> bytes, const ReadOptions& options) {
  Pack pack;
  pack.bytes_ = bytes;
  return validate(std::move(pack), options);
}

std::span<const uint8_t> Pack::stored(uint32_t chunk) const {
  const ChunkEntry& e = toc_[chunk];
  return bytes_.subspan(e.offset, e.stored_size);
}

void Pack::release(uint32_t chunk) const {
  if (!mapping_ || !mapping_->addr || chunk >= toc_.size()) return;
  const uintptr_t page = uintptr_t(::sysconf(_SC_PAGESIZE));
  const uintptr_t begin = uintptr_t(bytes_.data() + toc_[chunk].offset);
  const uintptr_t end = begin + toc_[chunk].stored_size;
  const uintptr_t first = (begin + page - 1) / page * page, last = end / page * page;
  // Pages shared with a neighbouring chunk stay; the chunk's own pages go back to the system
  // (and read as zeros if touched again).
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_DONTNEED);
}

std::optional<uint32_t> Pack::find(ChunkKind kind) const {
  for (uint32_t i = 0; i < toc_.size(); ++i)
    if (toc_[i].kind == uint32_t(kind)) return i;
  return std::nullopt;
}

std::span<const float> Pack::ground_heights() const {
  auto c = find(ChunkKind::GroundHeights);
  if (!c) return {};
  auto s = stored(*c);
  return {reinterpret_cast<const float*>(s.data()), s.size() / sizeof(float)};
}

std::string_view Pack::string(StringRef ref) const {
  if (ref.offset >= strings_.size()) return {};
  return std::string_view(strings_.data() + ref.offset);
}

std::optional<uint32_t> Pack::texture_mip(uint32_t texture, uint32_t face, uint32_t mip) const {
  auto textures = table<Texture>();
  if (texture >= textures.size() || face >= textures[texture].face_count ||
      mip >= textures[texture].mip_count)
    return std::nullopt;
  return mip_chunks_[texture][size_t(face) * textures[texture].mip_count + mip];
}

Status Pack::decode(uint32_t chunk, std::span<uint8_t> out) const {
  if (chunk >= toc_.size())
    return Error{ErrorKind::InvalidArgument, "no chunk " + std::to_string(chunk)};
  const ChunkEntry& e = toc_[chunk];
  if (out.size() != e.raw_size)
    return Error{ErrorKind::InvalidArgument,
                 "output holds " + std::to_string(out.size()) + " bytes, the chunk decodes to " +
                     std::to_string(e.raw_size),
                 chunk, e.offset};
  const auto src = stored(chunk);
  // Strides and counts were validated by open(), so the decoders' preconditions hold.
  if (e.codec == uint16_t(Codec::Raw)) {
    if (!src.empty()) std::memcpy(out.data(), src.data(), src.size());
  } else if (e.codec == uint16_t(Codec::MeshoptVertex)) {
    if (meshopt_decodeVertexBuffer(out.data(), e.count, e.stride, src.data(), src.size()) != 0)
      return Error{ErrorKind::DecodeFailed, "meshopt vertex decoder rejected the chunk", chunk,
                   e.offset};
  } else if (e.codec == uint16_t(Codec::MeshoptIndex)) {
    if (meshopt_decodeIndexBuffer(out.data(), e.count, e.stride, src.data(), src.size()) != 0)
      return Error{ErrorKind::DecodeFailed, "meshopt index decoder rejected the chunk", chunk,
                   e.offset};
  } else {
    return Error{ErrorKind::BadCodec, "unknown codec", chunk, e.offset};
  }

  if (e.kind == uint32_t(ChunkKind::Indices)) {
    const uint64_t vertices = toc_[e.param0].count;
    auto index_at = [&](uint64_t k) {
      if (e.stride == 2) {
        uint16_t v;
        std::memcpy(&v, out.data() + 2 * k, 2);
        return uint32_t(v);
      }
      uint32_t v;
      std::memcpy(&v, out.data() + 4 * k, 4);
      return v;
    };
    for (uint64_t k = 0; k < e.count; ++k) {
      const uint32_t idx = index_at(k);
      if (idx >= vertices)
        return Error{ErrorKind::IndexOutOfRange,
                     "index " + std::to_string(k) + " is " + std::to_string(idx) +
                         ", not below the vertex count " + std::to_string(vertices),
                     chunk,
                     e.codec == uint16_t(Codec::Raw) ? e.offset + k * e.stride : e.offset};
    }
    // Batches draw their range offset by base_vertex; that sum must stay in range too.
    const auto batches = table<Batch>();
    for (size_t r = 0; r < batches.size(); ++r) {
      const Batch& b = batches[r];
      if (b.index_chunk != chunk) continue;
      for (uint64_t k = b.first_index; k < uint64_t(b.first_index) + b.index_count; ++k) {
        const uint32_t idx = index_at(k);
        if (uint64_t(idx) + b.base_vertex >= vertices)
          return Error{ErrorKind::IndexOutOfRange,
                       "batch " + std::to_string(r) + " index " + std::to_string(k) + " is " +
                           std::to_string(idx) + " + base vertex " +
                           std::to_string(b.base_vertex) + ", not below the vertex count " +
                           std::to_string(vertices),
                       int64_t(*find(ChunkKind::Batches)),
                       toc_[*find(ChunkKind::Batches)].offset + r * sizeof(Batch)};
      }
    }
  }
  return {};
}

}  // namespace meadow::pack
