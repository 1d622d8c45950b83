#include "meadow/cook/texture_cache.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "meadow/cook/file_io.h"
#include "meadow/pack/writer.h"

namespace meadow::cook {

namespace fs = std::filesystem;

namespace {

// Bumped whenever the entry layout changes: an entry of another version is a miss.
constexpr char kMagic[8] = {'M', 'E', 'A', 'D', 'T', 'X', 'C', '1'};

class Out {
 public:
  template <class T>
  void pod(const T& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof v);
  }
  void blob(const void* data, size_t n) {
    pod(uint64_t(n));
    const auto* p = static_cast<const uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + n);
  }
  void str(const std::string& s) { blob(s.data(), s.size()); }
  std::vector<uint8_t> bytes;
};

// Reads back what Out wrote, failing (never throwing) on anything short or out of range.
class In {
 public:
  In(const uint8_t* p, size_t n) : p_(p), end_(p + n) {}
  template <class T>
  bool pod(T& v) {
    if (size_t(end_ - p_) < sizeof v) return false;
    std::memcpy(&v, p_, sizeof v);
    p_ += sizeof v;
    return true;
  }
  bool blob(std::vector<uint8_t>& out) {
    uint64_t n = 0;
    if (!pod(n) || n > uint64_t(end_ - p_)) return false;
    out.assign(p_, p_ + n);
    p_ += n;
    return true;
  }
  bool str(std::string& out) {
    uint64_t n = 0;
    if (!pod(n) || n > uint64_t(end_ - p_)) return false;
    out.assign(reinterpret_cast<const char*>(p_), size_t(n));
    p_ += n;
    return true;
  }
  bool at_end() const { return p_ == end_; }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

std::vector<uint8_t> serialize(const CookedTexture& t, bool inferred_cutout, const std::vector<Diagnostic>& warnings) {
  Out o;
  o.bytes.insert(o.bytes.end(), kMagic, kMagic + sizeof kMagic);
  o.str(t.name);
  o.pod(t.width), o.pod(t.height), o.pod(t.faces), o.pod(t.flags), o.pod(t.format), o.pod(t.mip_count);
  o.pod(t.alpha_coverage), o.pod(t.cutoff), o.pod(uint8_t(t.has_alpha)), o.pod(uint8_t(inferred_cutout));
  o.pod(t.quality.psnr_db), o.pod(t.quality.encode_ms), o.pod(t.quality.max_coverage_error);
  o.pod(t.quality.rgba8_bytes);
  o.str(t.quality.fit);
  o.str(t.quality.kept_rgba8);
  o.pod(uint64_t(warnings.size()));
  for (const Diagnostic& d : warnings) {
    o.str(d.file);
    o.pod(int32_t(d.line));
    o.str(d.message);
  }
  o.pod(uint64_t(t.mips.size()));
  for (const auto& mip : t.mips) o.blob(mip.data(), mip.size());
  o.pod(pack::hash_bytes(o.bytes));  // last: a torn or flipped entry fails this
  return o.bytes;
}

bool deserialize(const std::vector<uint8_t>& bytes, CachedTexture& e) {
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return false;
  uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
  if (sum != pack::hash_bytes(std::span(bytes.data(), bytes.size() - 8))) return false;
  In in(bytes.data() + sizeof kMagic, bytes.size() - sizeof kMagic - 8);
  CookedTexture& t = e.texture;
  uint8_t has_alpha = 0, inferred = 0;
  uint64_t warnings = 0, mips = 0;
  if (!in.str(t.name) || !in.pod(t.width) || !in.pod(t.height) || !in.pod(t.faces) || !in.pod(t.flags) ||
      !in.pod(t.format) || !in.pod(t.mip_count) || !in.pod(t.alpha_coverage) || !in.pod(t.cutoff) ||
      !in.pod(has_alpha) || !in.pod(inferred) || !in.pod(t.quality.psnr_db) || !in.pod(t.quality.encode_ms) ||
      !in.pod(t.quality.max_coverage_error) || !in.pod(t.quality.rgba8_bytes) || !in.str(t.quality.fit) ||
      !in.str(t.quality.kept_rgba8) || !in.pod(warnings) || warnings > 64)
    return false;
  t.has_alpha = has_alpha != 0;
  e.inferred_cutout = inferred != 0;
  e.warnings.resize(size_t(warnings));
  for (Diagnostic& d : e.warnings) {
    int32_t line = 0;
    if (!in.str(d.file) || !in.pod(line) || !in.str(d.message)) return false;
    d.line = line;
    d.severity = Diagnostic::Severity::Warning;
  }
  // The shape a cooked texture has: what a checksum cannot vouch for (an entry written by a
  // cooker whose encoding differed without a new version) must still make a valid pack.
  if (t.format > pack::kTextureFormatMax || (t.faces != 1 && t.faces != 6) || t.width == 0 || t.height == 0 ||
      t.width > 16384 || t.height > 16384 || (t.flags & ~pack::kKnownTextureFlags) != 0)
    return false;
  uint32_t full_chain = 1;
  while ((std::max(t.width, t.height) >> full_chain) != 0) ++full_chain;
  if (t.mip_count != full_chain) return false;
  if (!in.pod(mips) || mips != uint64_t(t.faces) * t.mip_count) return false;
  const auto format = pack::TextureFormat(t.format);
  t.mips.resize(size_t(mips));
  for (size_t i = 0; i < t.mips.size(); ++i) {
    if (!in.blob(t.mips[i])) return false;
    const uint32_t level = uint32_t(i % t.mip_count);
    if (t.mips[i].size() != pack::mip_blocks(format, t.width, t.height, level) * pack::texture_block_bytes(format))
      return false;
  }
  return in.at_end();
}

}  // namespace

TextureKey& TextureKey::add(std::string_view text) {
  const uint64_t n = text.size();
  const auto* p = reinterpret_cast<const uint8_t*>(&n);
  bytes_.insert(bytes_.end(), p, p + sizeof n);  // length first: "ab"+"c" differs from "a"+"bc"
  bytes_.insert(bytes_.end(), text.begin(), text.end());
  return *this;
}

TextureKey& TextureKey::add(double value) {
  const auto* p = reinterpret_cast<const uint8_t*>(&value);
  bytes_.insert(bytes_.end(), p, p + sizeof value);
  return *this;
}

bool TextureKey::add_image(const TextureRef& ref) {
  if (ref.embedded.empty()) return false;  // missing or unreadable: cooked (or replaced) each time
  const uint64_t h = pack::hash_bytes(ref.embedded);
  add(double(ref.embedded.size())).add(std::string_view(reinterpret_cast<const char*>(&h), sizeof h));
  // Decode warnings name the image: the same bytes under another name are another entry.
  add(ref.path.empty() ? ref.named_in + " (" + ref.embedded_name + ")" : ref.path.string());
  return true;
}

TextureRef read_image(const TextureRef& ref) {
  TextureRef r = ref;
  if (r.embedded.empty() && !r.path.empty() && !r.missing) {
    std::string error;
    if (!read_file(r.path, r.embedded, error)) r.embedded.clear();  // decode_image says why
  }
  return r;
}

uint64_t TextureKey::value() const { return pack::hash_bytes(bytes_); }

TextureCache::TextureCache(fs::path dir, bool read) : dir_(std::move(dir)), read_(read) {
  if (dir_.empty()) return;
  // Two cooks of one pack at once (the add-on's and a build's) would prune each other's new
  // entries: the folder is held for the whole cook of the pack. Cooks of other packs, which the
  // per-pack build steps run side by side, use other folders.
  std::error_code ec;
  fs::create_directories(dir_, ec);
  lock_fd_ = ::open((dir_ / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  while (lock_fd_ >= 0 && ::flock(lock_fd_, LOCK_EX) != 0 && errno == EINTR) {
  }
  if (lock_fd_ < 0) dir_.clear();  // no cache rather than a shared one: only slower
}

TextureCache::~TextureCache() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

fs::path TextureCache::path_of(uint64_t key) const {
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.tex", static_cast<unsigned long long>(key));
  return dir_ / name;
}

bool TextureCache::find(uint64_t key, CachedTexture& out) {
  if (!enabled() || !read_) return false;
  const fs::path p = path_of(key);
  std::vector<uint8_t> bytes;
  std::string error;
  if (!read_file(p, bytes, error)) return false;
  CachedTexture e;
  if (!deserialize(bytes, e)) return false;  // damaged: cooked again and overwritten by store()
  out = std::move(e);
  std::lock_guard lock(mutex_);
  used_.insert(p.filename().string());
  return true;
}

void TextureCache::store(uint64_t key, const CookedTexture& texture, bool inferred_cutout,
                         const std::vector<Diagnostic>& warnings) {
  if (!enabled()) return;
  const fs::path p = path_of(key);
  {
    std::lock_guard lock(mutex_);
    used_.insert(p.filename().string());
  }
  std::error_code ec;
  fs::create_directories(dir_, ec);
  // No fsync: an entry lost to a machine crash is a miss, and a torn one fails its checksum.
  pack::WriteOptions options;
  options.sync = false;
  (void)pack::write_file_atomic(p, serialize(texture, inferred_cutout, warnings), options);
}

void TextureCache::prune() {
  if (!enabled()) return;
  std::error_code ec;
  std::lock_guard lock(mutex_);
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code ignored;  // gone already: harmless
    if (name != ".lock" && !used_.count(name)) fs::remove(it->path(), ignored);
  }
}

bool TextureCache::find_or_cook(std::optional<uint64_t> key, CachedTexture& out, Diagnostics& diags,
                                const std::function<bool()>& make) {
  if (key && find(*key, out)) {
    out.texture.cached = true;
    for (const Diagnostic& d : out.warnings) diags.warn(d.file, d.line, d.message);
    return true;
  }
  if (!make()) return false;
  if (key) store(*key, out.texture, out.inferred_cutout, diags.items());
  return true;
}

fs::path texture_cache_root(const fs::path& out_dir) { return out_dir / ".meadow-cook-cache.d"; }

fs::path texture_cache_dir(const fs::path& out_dir, const std::string& pack) {
  return texture_cache_root(out_dir) / fs::path(pack).stem();
}

}  // namespace meadow::cook
