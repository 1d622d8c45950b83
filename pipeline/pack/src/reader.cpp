#include "meadow/pack/reader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <meshoptimizer.h>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>
#include <string>

#include "validator.h"  // the checks validate() runs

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

using detail::hex;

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

  detail::Validator v(pack.bytes_, pack.header_, pack.toc_);
  if (Status s = v.structure(); !s) return s.error();
  if (options.verify_checksums)
    if (Status s = v.checksums(); !s) return s.error();
  if (Status s = v.kinds(); !s) return s.error();
  if (Status s = v.strings(pack.strings_); !s) return s.error();
  if (Status s = v.tables(); !s) return s.error();
  pack.mip_chunks_ = v.take_mips();

  if (options.verify_payloads)
    if (Status s = pack.decode_payloads(options.payload_jobs); !s) return s.error();
  return pack;
}

Status Pack::decode_payloads(unsigned jobs) const {
  std::vector<uint32_t> chunks;
  for (uint32_t i = 0; i < toc_.size(); ++i) {
    const ChunkEntry& e = toc_[i];
    if (e.codec != uint16_t(Codec::Raw) || e.kind == uint32_t(ChunkKind::Indices)) chunks.push_back(i);
  }
  // Each chunk's status in its place, so that the first failing chunk is reported: chunks past
  // one that failed are not decoded (nothing there changes the verdict), those before it all are.
  std::vector<Status> status(chunks.size());
  std::atomic<size_t> next{0}, first_bad{chunks.size()};
  std::mutex thrown_lock;
  std::exception_ptr thrown;  // what a thread threw (out of memory), rethrown once all have ended
  auto work = [&] {
    try {
      std::vector<uint8_t> scratch;
      for (size_t k; (k = next++) < chunks.size() && k < first_bad.load();) {
        scratch.resize(toc_[chunks[k]].raw_size);
        status[k] = decode(chunks[k], scratch);
        if (status[k]) continue;
        size_t was = first_bad.load();
        while (k < was && !first_bad.compare_exchange_weak(was, k)) {
        }
      }
    } catch (...) {
      const std::lock_guard<std::mutex> hold(thrown_lock);
      if (!thrown) thrown = std::current_exception();
      next = chunks.size();
    }
  };
  {
    std::vector<std::jthread> helpers;  // joined on leaving the block
    for (unsigned t = 1; t < std::min<size_t>(jobs, chunks.size()); ++t) helpers.emplace_back(work);
    work();
  }
  if (thrown) std::rethrow_exception(thrown);
  for (Status& s : status)
    if (!s) return s;
  return {};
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
