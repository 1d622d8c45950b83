// Errors of the pack library. Bad data is never an assert or a crash: every entry point that
// touches bytes it did not produce returns one of these.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace meadow::pack {

enum class ErrorKind {
  Io,                    // the file could not be opened, mapped, written or renamed
  Truncated,             // fewer bytes than the header (or the header's file_size) needs
  TrailingData,          // more bytes than the header's file_size, or after the last payload
  BadMagic,
  UnsupportedVersion,
  UnknownRequiredFlag,   // a header flag this reader must understand but does not
  BadHeader,             // header fields inconsistent (sizes, TOC placement, reserved bits)
  TocOutOfBounds,
  ChunkOutOfBounds,
  ChunkOverlap,
  ChunkMisaligned,
  CountOverflow,         // count * stride does not fit in 64 bits
  BadStride,             // stride or sizes disagree with the chunk kind or codec
  BadCodec,              // unknown codec, or a codec the chunk kind cannot use
  BadEnum,               // an enum field holds a value this version does not define
  UnknownRequiredChunk,  // a required chunk of a kind this reader does not know
  DuplicateChunk,        // a second chunk of a kind that must appear once
  ChecksumMismatch,      // a chunk's stored bytes do not hash to its checksum
  ContentHashMismatch,   // TOC, padding or payloads do not hash to the header's content hash
  BadString,             // a string reference outside the table or not NUL-terminated
  BadReference,          // an index into another table or chunk that does not exist
  IndexOutOfRange,       // a vertex index at or above its vertex chunk's vertex count
  DecodeFailed,          // a meshopt decoder rejected the stored bytes
  BadValue,              // a non-finite float, empty bounds, a range that does not fit
  MissingData,           // a texture mip or face that the table promises is absent
  InvalidArgument,       // the caller (not the file) asked for something impossible
};

const char* error_kind_name(ErrorKind kind);

struct Error {
  static constexpr int64_t kNoChunk = -1;

  ErrorKind kind = ErrorKind::Io;
  std::string message;      // what is wrong, in words, without the file name
  int64_t chunk = kNoChunk;  // TOC index of the chunk at fault, when there is one
  uint64_t offset = 0;       // file offset of the first offending byte, when known

  // "WHAT (chunk N, offset X)", the form meadow-pack prints after "PACK: error: ".
  std::string describe() const;
};

// A value or an Error. Small on purpose: the project targets C++20, which has no std::expected.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Success, or an Error.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}

  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};

}  // namespace meadow::pack
