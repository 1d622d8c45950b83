#include <string>

#include "meadow/pack/error.h"
#include "meadow/pack/format.h"

namespace meadow::pack {

const char* chunk_kind_name(uint32_t kind) {
  switch (ChunkKind(kind)) {
    case ChunkKind::Strings: return "Strings";
    case ChunkKind::VertexLayouts: return "VertexLayouts";
    case ChunkKind::Vertices: return "Vertices";
    case ChunkKind::Indices: return "Indices";
    case ChunkKind::Batches: return "Batches";
    case ChunkKind::Meshes: return "Meshes";
    case ChunkKind::Materials: return "Materials";
    case ChunkKind::Textures: return "Textures";
    case ChunkKind::TextureData: return "TextureData";
    case ChunkKind::Instances: return "Instances";
    case ChunkKind::Lights: return "Lights";
    case ChunkKind::Tour: return "Tour";
    case ChunkKind::Paths: return "Paths";
    case ChunkKind::PathSamples: return "PathSamples";
    case ChunkKind::Sky: return "Sky";
    case ChunkKind::Settings: return "Settings";
    case ChunkKind::PackRefs: return "PackRefs";
    case ChunkKind::CameraBounds: return "CameraBounds";
    case ChunkKind::GroundGrid: return "GroundGrid";
    case ChunkKind::GroundHeights: return "GroundHeights";
    case ChunkKind::Emitters: return "Emitters";
  }
  return nullptr;
}

const char* codec_name(uint16_t codec) {
  switch (Codec(codec)) {
    case Codec::Raw: return "raw";
    case Codec::MeshoptVertex: return "meshopt-vertex";
    case Codec::MeshoptIndex: return "meshopt-index";
  }
  return "unknown";
}

const char* texture_format_name(uint8_t format) {
  switch (TextureFormat(format)) {
    case TextureFormat::RGBA8: return "RGBA8";
    case TextureFormat::RG8: return "RG8";
    case TextureFormat::R8: return "R8";
    case TextureFormat::BC1: return "BC1";
    case TextureFormat::BC3: return "BC3";
    case TextureFormat::BC4: return "BC4";
    case TextureFormat::BC5: return "BC5";
  }
  return nullptr;
}

const char* pack_kind_name(uint16_t kind) {
  switch (PackKind(kind)) {
    case PackKind::Static: return "static";
    case PackKind::Trees: return "trees";
    case PackKind::Balloon: return "balloon";
    case PackKind::Scene: return "scene";
    case PackKind::Model: return "model";
  }
  return nullptr;
}

std::string pack_file_name(PackKind kind) {
  const char* name = pack_kind_name(uint16_t(kind));
  return name ? std::string(name) + ".mpk" : std::string();
}

std::optional<PackKind> pack_kind_of_file(std::string_view file) {
  if (file.ends_with(".mpk")) file.remove_suffix(4);
  for (uint16_t k = kPackKindMin; k <= kPackKindMax; ++k)
    if (file == pack_kind_name(k)) return PackKind(k);
  return std::nullopt;
}

const char* error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Io: return "io";
    case ErrorKind::Truncated: return "truncated";
    case ErrorKind::TrailingData: return "trailing-data";
    case ErrorKind::BadMagic: return "bad-magic";
    case ErrorKind::UnsupportedVersion: return "unsupported-version";
    case ErrorKind::UnknownRequiredFlag: return "unknown-required-flag";
    case ErrorKind::BadHeader: return "bad-header";
    case ErrorKind::TocOutOfBounds: return "toc-out-of-bounds";
    case ErrorKind::ChunkOutOfBounds: return "chunk-out-of-bounds";
    case ErrorKind::ChunkOverlap: return "chunk-overlap";
    case ErrorKind::ChunkMisaligned: return "chunk-misaligned";
    case ErrorKind::CountOverflow: return "count-overflow";
    case ErrorKind::BadStride: return "bad-stride";
    case ErrorKind::BadCodec: return "bad-codec";
    case ErrorKind::BadEnum: return "bad-enum";
    case ErrorKind::UnknownRequiredChunk: return "unknown-required-chunk";
    case ErrorKind::DuplicateChunk: return "duplicate-chunk";
    case ErrorKind::ChecksumMismatch: return "checksum-mismatch";
    case ErrorKind::ContentHashMismatch: return "content-hash-mismatch";
    case ErrorKind::BadString: return "bad-string";
    case ErrorKind::BadReference: return "bad-reference";
    case ErrorKind::IndexOutOfRange: return "index-out-of-range";
    case ErrorKind::DecodeFailed: return "decode-failed";
    case ErrorKind::BadValue: return "bad-value";
    case ErrorKind::MissingData: return "missing-data";
    case ErrorKind::InvalidArgument: return "invalid-argument";
  }
  return "unknown";
}

std::string Error::describe() const {
  std::string s = message;
  if (chunk != kNoChunk || offset != 0 || kind != ErrorKind::Io) {
    s += " (";
    if (chunk != kNoChunk) s += "chunk " + std::to_string(chunk) + ", ";
    char buf[32];
    std::snprintf(buf, sizeof buf, "offset 0x%llx", static_cast<unsigned long long>(offset));
    s += buf;
    s += ")";
  }
  return s;
}

}  // namespace meadow::pack
