#include "meadow/pack/writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <meshoptimizer.h>
#include <mutex>
#define XXH_STATIC_LINKING_ONLY  // XXH64_state_t on the stack
#include <xxhash.h>

namespace meadow::pack {

namespace {

// meshopt's encoder versions are process-wide settings; pin them once to the versions the
// format names so no other code in the process can change what a pack contains.
void pin_meshopt_versions() {
  static std::once_flag once;
  std::call_once(once, [] {
    meshopt_encodeVertexVersion(0);
    meshopt_encodeIndexVersion(1);
  });
}

uint64_t align_up(uint64_t v, uint64_t a) { return (v + a - 1) / a * a; }

Error io_error(const std::filesystem::path& path, const char* what, int err) {
  return Error{ErrorKind::Io, std::string(what) + " " + path.string() + ": " + std::strerror(err)};
}

}  // namespace

uint64_t hash_bytes(std::span<const uint8_t> bytes) {
  return XXH64(bytes.data(), bytes.size(), 0);
}

uint64_t content_hash(std::span<const uint8_t> file) {
  FileHeader h;
  std::memcpy(&h, file.data(), sizeof h);
  h.content_hash = 0;
  XXH64_state_t state;
  XXH64_reset(&state, 0);
  XXH64_update(&state, &h, sizeof h);
  XXH64_update(&state, file.data() + sizeof h, file.size() - sizeof h);
  return XXH64_digest(&state);
}

PackBuilder::PackBuilder(PackKind kind) : kind_(kind) {}

StringRef PackBuilder::add_string(std::string_view text) {
  text = text.substr(0, text.find('\0'));
  if (text.empty()) return StringRef{0};
  if (auto it = string_offsets_.find(text); it != string_offsets_.end()) return {it->second};
  uint32_t offset = uint32_t(strings_.size());
  strings_.insert(strings_.end(), text.begin(), text.end());
  strings_.push_back('\0');
  string_offsets_.emplace(std::string(text), offset);
  return StringRef{offset};
}

uint32_t PackBuilder::add_chunk(uint32_t kind, Codec codec, uint16_t flags,
                                std::vector<uint8_t> stored, uint64_t raw_size, uint64_t count,
                                uint32_t stride, uint32_t param0, uint32_t param1) {
  ChunkEntry e{};
  e.kind = kind;
  e.codec = uint16_t(codec);
  e.flags = flags;
  e.stored_size = stored.size();
  e.raw_size = raw_size;
  e.count = count;
  e.stride = stride;
  e.param0 = param0;
  e.param1 = param1;
  e.checksum = hash_bytes(stored);
  chunks_.push_back(Pending{e, std::move(stored)});
  return uint32_t(chunks_.size() - 1);
}

Result<uint32_t> PackBuilder::add_vertices(std::span<const uint8_t> vertices, uint32_t stride,
                                           uint32_t layout, Codec codec) {
  if (stride == 0 || vertices.size() % stride != 0)
    return Error{ErrorKind::InvalidArgument, "vertex bytes are not a whole number of vertices"};
  const size_t count = vertices.size() / stride;
  std::vector<uint8_t> stored;
  if (codec == Codec::Raw) {
    stored.assign(vertices.begin(), vertices.end());
  } else if (codec == Codec::MeshoptVertex) {
    if (stride % 4 != 0 || stride > kMaxVertexStride)
      return Error{ErrorKind::InvalidArgument,
                   "meshopt vertex codec needs a stride that is a multiple of 4, at most 256"};
    pin_meshopt_versions();
    stored.resize(meshopt_encodeVertexBufferBound(count, stride));
    size_t n = meshopt_encodeVertexBuffer(stored.data(), stored.size(), vertices.data(), count,
                                          stride);
    if (n == 0) return Error{ErrorKind::InvalidArgument, "meshopt vertex encoding failed"};
    stored.resize(n);
  } else {
    return Error{ErrorKind::InvalidArgument, "vertices take the raw or meshopt vertex codec"};
  }
  return add_chunk(uint32_t(ChunkKind::Vertices), codec, kChunkRequired, std::move(stored),
                   vertices.size(), count, stride, layout, 0);
}

Result<EncodedIndices> encode_indices(std::span<const uint32_t> indices, uint32_t index_size,
                                      uint64_t vertex_count, Codec codec) {
  if (index_size != 2 && index_size != 4)
    return Error{ErrorKind::InvalidArgument, "index size must be 2 or 4"};
  if (indices.size() % 3 != 0)
    return Error{ErrorKind::InvalidArgument, "indices must form a triangle list"};
  for (uint32_t i : indices) {
    if (i >= vertex_count)
      return Error{ErrorKind::InvalidArgument, "index " + std::to_string(i) +
                                                   " is not below the vertex count " +
                                                   std::to_string(vertex_count)};
    if (index_size == 2 && i > 0xFFFF)
      return Error{ErrorKind::InvalidArgument, "index does not fit in 16 bits"};
  }
  EncodedIndices e;
  e.count = indices.size();
  e.vertex_count = vertex_count;
  e.index_size = index_size;
  e.codec = codec;
  if (codec == Codec::Raw) {
    e.stored.resize(indices.size() * index_size);
    for (size_t k = 0; k < indices.size(); ++k) {
      if (index_size == 2) {
        uint16_t v = uint16_t(indices[k]);
        std::memcpy(e.stored.data() + 2 * k, &v, 2);
      } else {
        std::memcpy(e.stored.data() + 4 * k, &indices[k], 4);
      }
    }
  } else if (codec == Codec::MeshoptIndex) {
    pin_meshopt_versions();
    e.stored.resize(meshopt_encodeIndexBufferBound(indices.size(), vertex_count));
    size_t n = meshopt_encodeIndexBuffer(e.stored.data(), e.stored.size(), indices.data(),
                                         indices.size());
    if (n == 0) return Error{ErrorKind::InvalidArgument, "meshopt index encoding failed"};
    e.stored.resize(n);
  } else {
    return Error{ErrorKind::InvalidArgument, "indices take the raw or meshopt index codec"};
  }
  return e;
}

Result<uint64_t> PackBuilder::vertex_count_of(uint32_t chunk) const {
  if (chunk >= chunks_.size() || chunks_[chunk].entry.kind != uint32_t(ChunkKind::Vertices))
    return Error{ErrorKind::InvalidArgument, "indices must refer to a Vertices chunk"};
  return chunks_[chunk].entry.count;
}

Result<uint32_t> PackBuilder::add_indices(std::span<const uint32_t> indices, uint32_t index_size,
                                          uint32_t vertex_chunk, Codec codec) {
  const auto vertex_count = vertex_count_of(vertex_chunk);
  if (!vertex_count) return vertex_count.error();
  auto encoded = encode_indices(indices, index_size, *vertex_count, codec);
  if (!encoded) return encoded.error();
  return add_indices(std::move(*encoded), vertex_chunk);
}

Result<uint32_t> PackBuilder::add_indices(EncodedIndices encoded, uint32_t vertex_chunk) {
  const auto vertex_count = vertex_count_of(vertex_chunk);
  if (!vertex_count) return vertex_count.error();
  if (*vertex_count != encoded.vertex_count)
    return Error{ErrorKind::InvalidArgument, "the indices were encoded for another vertex count"};
  const uint64_t raw_size = encoded.count * encoded.index_size;
  return add_chunk(uint32_t(ChunkKind::Indices), encoded.codec, kChunkRequired,
                   std::move(encoded.stored), raw_size, encoded.count, encoded.index_size,
                   vertex_chunk, 0);
}

uint32_t PackBuilder::add_texture_mip(uint32_t texture, uint32_t face, uint32_t mip,
                                      std::span<const uint8_t> blocks, uint32_t block_bytes) {
  return add_chunk(uint32_t(ChunkKind::TextureData), Codec::Raw, kChunkRequired,
                   std::vector<uint8_t>(blocks.begin(), blocks.end()), blocks.size(),
                   block_bytes ? blocks.size() / block_bytes : 0, block_bytes,
                   texture, face << 16 | mip);
}

uint32_t PackBuilder::add_ground(const GroundGrid& grid, std::span<const float> heights, uint16_t flags) {
  add_row(grid, flags);
  const auto* p = reinterpret_cast<const uint8_t*>(heights.data());
  return add_chunk(uint32_t(ChunkKind::GroundHeights), Codec::Raw, flags,
                   std::vector<uint8_t>(p, p + heights.size_bytes()), heights.size_bytes(),
                   heights.size(), sizeof(float), 0, 0);
}

std::vector<uint8_t> PackBuilder::serialize() const {
  std::vector<ChunkEntry> toc;
  std::vector<const std::vector<uint8_t>*> payloads;
  toc.reserve(chunks_.size() + 1);
  for (const Pending& p : chunks_) {
    toc.push_back(p.entry);
    payloads.push_back(&p.stored);
  }
  std::vector<uint8_t> string_bytes;
  if (strings_.size() > 1) {
    string_bytes.assign(strings_.begin(), strings_.end());
    ChunkEntry e{};
    e.kind = uint32_t(ChunkKind::Strings);
    e.codec = uint16_t(Codec::Raw);
    e.flags = kChunkRequired;
    e.stored_size = e.raw_size = e.count = string_bytes.size();
    e.stride = 1;
    e.checksum = hash_bytes(string_bytes);
    toc.push_back(e);
    payloads.push_back(&string_bytes);
  }

  const uint64_t toc_end = sizeof(FileHeader) + toc.size() * sizeof(ChunkEntry);
  uint64_t cursor = toc_end;
  bool compressed = false;
  for (ChunkEntry& e : toc) {
    const uint64_t align =
        e.stored_size >= kLargePayloadThreshold ? kLargePayloadAlignment : kPayloadAlignment;
    e.offset = align_up(cursor, align);
    cursor = e.offset + e.stored_size;
    compressed |= e.codec != uint16_t(Codec::Raw);
  }

  std::vector<uint8_t> out(cursor, 0);
  std::memcpy(out.data() + sizeof(FileHeader), toc.data(), toc.size() * sizeof(ChunkEntry));
  for (size_t i = 0; i < toc.size(); ++i) {
    if (!payloads[i]->empty())
      std::memcpy(out.data() + toc[i].offset, payloads[i]->data(), payloads[i]->size());
  }

  FileHeader h{};
  std::memcpy(h.magic, kMagic, sizeof(kMagic));
  h.version = kFormatVersion;
  h.kind = uint16_t(kind_);
  h.header_size = sizeof(FileHeader);
  h.required_flags = 0;
  h.optional_flags = compressed ? kOptionalCompressed : 0u;
  h.toc_offset = sizeof(FileHeader);
  h.toc_count = uint32_t(toc.size());
  h.toc_entry_size = sizeof(ChunkEntry);
  h.file_size = out.size();
  std::memcpy(out.data(), &h, sizeof(h));
  h.content_hash = content_hash(out);
  std::memcpy(out.data(), &h, sizeof(h));
  return out;
}

namespace {

// A temporary file's name: ".NAME.tmp-XXXXXX" beside NAME.
bool is_temporary_name(const std::string& name) {
  const size_t at = name.rfind(".tmp-");
  return name.size() > 1 && name[0] == '.' && at != std::string::npos && at > 1 && name.size() - at == 11;
}

// The inode `fd` has is still the one `path` names.
bool still_named(int fd, const char* path) {
  struct stat a {}, b {};
  return ::fstat(fd, &a) == 0 && ::lstat(path, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

}  // namespace

Status write_file_atomic(const std::filesystem::path& path, std::span<const uint8_t> bytes,
                         const WriteOptions& options) {
  const std::filesystem::path dir =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  // The temporary file is locked (flock) from its creation until it has been renamed: a lock
  // that dies with its process is how remove_stale_temporaries tells a killed writer's file
  // from a live one's. A cleaner that took the new file in the instant before it was locked
  // has removed it: then it is made again.
  std::string tmpl;
  int fd = -1;
  for (int attempt = 0; attempt < 8 && fd < 0; ++attempt) {
    tmpl = dir.string() + "/." + path.filename().string() + ".tmp-XXXXXX";
    fd = ::mkstemp(tmpl.data());
    if (fd < 0) return io_error(path, "cannot create a temporary file for", errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0 || !still_named(fd, tmpl.c_str())) {
      ::close(fd);
      fd = -1;
    }
  }
  if (fd < 0) return io_error(path, "cannot lock a temporary file for", EAGAIN);
  auto told = [&](const char* p) {
    if (options.on_temporary) options.on_temporary(p);
  };
  told(tmpl.c_str());

  auto fail = [&](const char* what) {
    int err = errno;
    ::unlink(tmpl.c_str());
    told(nullptr);
    ::close(fd);
    return Status(io_error(path, what, err));
  };

  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return fail("cannot write");
    }
    done += size_t(n);
  }
  // mkstemp creates 0600; a pack is an ordinary build product.
  if (::fchmod(fd, 0644) != 0) return fail("cannot set permissions of");
  if (options.sync && ::fsync(fd) != 0) return fail("cannot flush");
  // Renamed while still open and locked, so no cleaner can take it in between.
  if (::rename(tmpl.c_str(), path.c_str()) != 0) return fail("cannot rename the temporary file onto");
  told(nullptr);
  if (::close(fd) != 0) return Status(io_error(path, "cannot close", errno));
  // Make the rename itself durable; a failure here cannot undo it, so it is not an error.
  if (!options.sync) return {};
  if (int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return {};
}

size_t remove_stale_temporaries(const std::filesystem::path& dir) {
  size_t removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!is_temporary_name(name)) continue;
    const int fd = ::open(it->path().c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0) continue;
    struct stat st {};
    // Unlocked means its writer is gone (killed, or the machine went down); and it is still
    // the file of that name (not a writer's new one that took the name since).
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_EX | LOCK_NB) == 0 &&
        still_named(fd, it->path().c_str()) && ::unlink(it->path().c_str()) == 0)
      ++removed;
    ::close(fd);
  }
  return removed;
}

}  // namespace meadow::pack
