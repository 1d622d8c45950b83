// meadow-pack: inspect, validate and compare packs. A thin CLI over the pack library: it maps
// arguments to calls and results to output and exit codes.
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "meadow/cli/args.h"
#include "meadow/pack/reader.h"
#include "meadow/version.h"

namespace {

using namespace meadow::pack;

// Exit codes.
constexpr int kOk = 0;
constexpr int kInvalid = 1;  // a pack is invalid or unreadable; for diff: the packs differ
constexpr int kUsage = 2;
constexpr int kDiffUnreadable = 3;  // diff only: a pack could not be read

const char* kUsageText =
    "usage: meadow-pack info PACK [--json]\n"
    "       meadow-pack validate [--quiet] PACK...\n"
    "       meadow-pack diff A B\n"
    "       meadow-pack --help | --version\n";

const char* kHelpText =
    "Inspect, validate and compare Meadow packs (.mpk).\n"
    "\n"
    "commands:\n"
    "  info PACK [--json]   header, chunks (kind, codec, sizes, checksum) and totals\n"
    "  validate PACK...     check every byte of each pack; one line per bad pack on stderr\n"
    "                       as 'PACK: error: WHAT (chunk N, offset X)'\n"
    "  diff A B             chunks added, removed or changed from A to B, and by how much\n"
    "\n"
    "exit codes:\n"
    "  0  success (validate: every pack is valid; diff: the packs have the same content)\n"
    "  1  a pack is invalid or unreadable (info, validate); the packs differ (diff)\n"
    "  2  usage error\n"
    "  3  diff only: a pack could not be read\n";

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string kind_text(uint32_t kind) {
  if (const char* n = chunk_kind_name(kind)) return n;
  char buf[32];
  std::snprintf(buf, sizeof buf, "?%08x", kind);
  return buf;
}

void report(const std::string& path, const Error& e) {
  std::fprintf(stderr, "%s: error: %s\n", path.c_str(), e.describe().c_str());
}

nlohmann::ordered_json totals_json(const PackSummary& s) {
  return {{"vertices", s.vertices},     {"triangles", s.triangles},
          {"batches", s.batches},       {"meshes", s.meshes},
          {"materials", s.materials},   {"instances", s.instances},
          {"textures", s.textures},     {"texture_bytes", s.texture_bytes},
          {"lights", s.lights},         {"tour_points", s.tour_points},
          {"paths", s.paths},           {"stored_bytes", s.stored_bytes},
          {"raw_bytes", s.raw_bytes},   {"unknown_chunks", s.unknown_chunks}};
}

// Samples of the ground heightfield that have ground under them.
uint64_t ground_samples(const Pack& pack) {
  uint64_t n = 0;
  for (float h : pack.ground_heights()) n += h != kNoGround;
  return n;
}

nlohmann::ordered_json chunks_json(const Pack& pack) {
  auto chunks = nlohmann::ordered_json::array();
  for (uint32_t i = 0; i < pack.chunks().size(); ++i) {
    const ChunkEntry& e = pack.chunks()[i];
    chunks.push_back({{"index", i},
                      {"kind", kind_text(e.kind)},
                      {"codec", codec_name(e.codec)},
                      {"required", bool(e.flags & kChunkRequired)},
                      {"offset", e.offset},
                      {"stored_size", e.stored_size},
                      {"raw_size", e.raw_size},
                      {"count", e.count},
                      {"stride", e.stride},
                      {"param0", e.param0},
                      {"param1", e.param1},
                      {"checksum", hex(e.checksum)}});
  }
  return chunks;
}

nlohmann::ordered_json textures_json(const Pack& pack) {
  auto textures = nlohmann::ordered_json::array();
  for (const Texture& t : pack.table<Texture>())
    textures.push_back({{"name", pack.string(t.name)},
                        {"width", t.width},
                        {"height", t.height},
                        {"faces", t.face_count},
                        {"mips", t.mip_count},
                        {"format", texture_format_name(t.format)},
                        {"srgb", bool(t.flags & kTextureSrgb)}});
  return textures;
}

// `info --json`: the header, every chunk and texture, the camera's bounds and the ground when the
// pack has them, and the totals, as one object.
void print_info_json(const std::string& path, const Pack& pack, const PackSummary& s) {
  const FileHeader& h = pack.header();
  nlohmann::ordered_json j;
  j["path"] = path;
  j["kind"] = pack_kind_name(h.kind);
  j["version"] = h.version;
  j["size"] = h.file_size;
  j["content_hash"] = hex(h.content_hash);
  j["compressed"] = bool(h.optional_flags & kOptionalCompressed);
  j["chunks"] = chunks_json(pack);
  j["textures"] = textures_json(pack);
  if (const CameraBounds* c = pack.single<CameraBounds>()) {
    auto& cj = j["camera_bounds"] = nlohmann::ordered_json::object();
    if (c->flags & kCameraBox) {
      cj["min"] = {c->min[0], c->min[1], c->min[2]};
      cj["max"] = {c->max[0], c->max[1], c->max[2]};
    } else {
      cj["min"] = cj["max"] = nullptr;
    }
    cj["clearance"] = c->clearance;
  }
  if (const GroundGrid* g = pack.single<GroundGrid>())
    j["ground"] = {{"origin", {g->origin[0], g->origin[1]}}, {"cell_size", g->cell_size}, {"columns", g->columns},
                   {"rows", g->rows}, {"min_height", g->min_height}, {"max_height", g->max_height},
                   {"samples_with_ground", ground_samples(pack)}};
  j["totals"] = totals_json(s);
  // Names are bytes to the reader: any that are not UTF-8 are shown as U+FFFD.
  std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
}

// A count as printf's %llu takes it.
unsigned long long llu(uint64_t v) { return static_cast<unsigned long long>(v); }

// The text form's tables: one line per chunk, then (when there are any) one per texture.
void print_chunk_and_texture_tables(const Pack& pack) {
  std::printf("%4s  %-13s %-14s %10s %10s %9s %6s  %s\n", "#", "kind", "codec", "stored", "raw",
              "count", "stride", "checksum");
  for (uint32_t i = 0; i < pack.chunks().size(); ++i) {
    const ChunkEntry& e = pack.chunks()[i];
    std::printf("%4u  %-13s %-14s %10llu %10llu %9llu %6u  %s\n", i, kind_text(e.kind).c_str(),
                codec_name(e.codec), llu(e.stored_size), llu(e.raw_size), llu(e.count), e.stride,
                hex(e.checksum).c_str());
  }
  const auto textures = pack.table<Texture>();
  if (!textures.empty()) std::printf("\n%4s  %-24s %11s %5s %4s  %s\n", "tex", "name", "size", "faces", "mips", "format");
  for (size_t t = 0; t < textures.size(); ++t) {
    const Texture& x = textures[t];
    const std::string size = std::to_string(x.width) + "x" + std::to_string(x.height);
    std::printf("%4zu  %-24s %11s %5u %4u  %s%s\n", t, std::string(pack.string(x.name)).c_str(), size.c_str(),
                unsigned(x.face_count), unsigned(x.mip_count), texture_format_name(x.format),
                (x.flags & kTextureSrgb) ? " sRGB" : "");
  }
}

// `info`: what print_info_json says, as lines for a person.
void print_info_text(const std::string& path, const Pack& pack, const PackSummary& s) {
  const FileHeader& h = pack.header();
  std::printf("%s: %s pack, format version %u, %llu bytes%s\n", path.c_str(),
              pack_kind_name(h.kind), h.version, llu(h.file_size),
              (h.optional_flags & kOptionalCompressed) ? ", compressed" : "");
  std::printf("content hash %s\n\n", hex(h.content_hash).c_str());
  print_chunk_and_texture_tables(pack);
  if (const CameraBounds* c = pack.single<CameraBounds>()) {
    if (c->flags & kCameraBox)
      std::printf("\ncamera: within [%g, %g, %g] .. [%g, %g, %g] (ceiling %g m), %g m above the ground\n",
                  double(c->min[0]), double(c->min[1]), double(c->min[2]), double(c->max[0]), double(c->max[1]),
                  double(c->max[2]), double(c->max[1]), double(c->clearance));
    else
      std::printf("\ncamera: no box, %g m above the ground\n", double(c->clearance));
  }
  if (const GroundGrid* g = pack.single<GroundGrid>())
    std::printf("\nground: %ux%u samples every %g m from x %g, z %g; heights %g .. %g m; %llu of %llu samples on ground\n",
                g->columns, g->rows, double(g->cell_size), double(g->origin[0]), double(g->origin[1]),
                double(g->min_height), double(g->max_height), llu(ground_samples(pack)),
                llu(uint64_t(g->columns) * g->rows));
  std::printf(
      "\ntotals: %llu vertices, %llu triangles, %llu batches, %llu meshes, %llu materials, "
      "%llu instances, %llu textures (%llu bytes), %llu lights, %llu tour points, %llu paths\n",
      llu(s.vertices), llu(s.triangles), llu(s.batches), llu(s.meshes), llu(s.materials), llu(s.instances),
      llu(s.textures), llu(s.texture_bytes), llu(s.lights), llu(s.tour_points), llu(s.paths));
  std::printf("payloads: %llu bytes stored, %llu bytes decoded\n", llu(s.stored_bytes),
              llu(s.raw_bytes));
}

int cmd_info(const std::string& path, bool json) {
  auto pack = Pack::open(path);
  if (!pack) {
    report(path, pack.error());
    return kInvalid;
  }
  const PackSummary s = summarize(*pack);
  if (json)
    print_info_json(path, *pack, s);
  else
    print_info_text(path, *pack, s);
  return kOk;
}

int cmd_validate(const std::vector<std::string>& paths, bool quiet) {
  int rc = kOk;
  for (const auto& p : paths) {
    auto pack = Pack::open(p);
    if (!pack) {
      report(p, pack.error());
      rc = kInvalid;
    } else if (!quiet) {
      std::printf("%s: ok (%s, %zu chunks)\n", p.c_str(), pack_kind_name(pack->header().kind),
                  pack->chunks().size());
    }
  }
  return rc;
}

int cmd_diff(const std::string& pa, const std::string& pb) {
  auto a = Pack::open(pa);
  auto b = Pack::open(pb);
  if (!a) report(pa, a.error());
  if (!b) report(pb, b.error());
  if (!a || !b) return kDiffUnreadable;

  auto label = [](const ChunkDiff& d) {
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + std::to_string(...) here.
    std::string s = kind_text(d.kind);
    if (d.param0 || d.param1) {
      s += '[';
      s += std::to_string(d.param0);
      s += ',';
      s += std::to_string(d.param1);
      s += ']';
    }
    if (d.ordinal) {
      s += '#';
      s += std::to_string(d.ordinal);
    }
    return s;
  };
  auto delta = [](uint64_t x, uint64_t y) {
    long long dlt = static_cast<long long>(y) - static_cast<long long>(x);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%llu -> %llu (%+lld)", static_cast<unsigned long long>(x),
                  static_cast<unsigned long long>(y), dlt);
    return std::string(buf);
  };
  int same = 0, changed = 0, added = 0, removed = 0;
  for (const ChunkDiff& d : diff(*a, *b)) {
    switch (d.change) {
      case ChunkDiff::Change::Same: ++same; break;
      case ChunkDiff::Change::Changed:
        ++changed;
        std::printf("changed  %-24s stored %s bytes, count %s\n", label(d).c_str(),
                    delta(d.a_stored, d.b_stored).c_str(), delta(d.a_count, d.b_count).c_str());
        break;
      case ChunkDiff::Change::Added:
        ++added;
        std::printf("added    %-24s %llu bytes, count %llu\n", label(d).c_str(),
                    static_cast<unsigned long long>(d.b_stored),
                    static_cast<unsigned long long>(d.b_count));
        break;
      case ChunkDiff::Change::Removed:
        ++removed;
        std::printf("removed  %-24s %llu bytes, count %llu\n", label(d).c_str(),
                    static_cast<unsigned long long>(d.a_stored),
                    static_cast<unsigned long long>(d.a_count));
        break;
    }
  }
  const bool kind_differs = a->header().kind != b->header().kind;
  if (kind_differs)
    std::printf("kind     %s -> %s\n", pack_kind_name(a->header().kind),
                pack_kind_name(b->header().kind));
  std::printf("%d same, %d changed, %d added, %d removed; file %s bytes\n", same, changed, added,
              removed, delta(a->size(), b->size()).c_str());
  return (changed || added || removed || kind_differs) ? kInvalid : kOk;
}

std::string unknown_command(const std::string& word) {
  std::string message = "unknown command '";  // appended piecewise: GCC 12 warns falsely on "'" + word
  message += word;
  message += '\'';
  return message;
}

int usage_error(const std::string& message) {
  std::fprintf(stderr, "meadow-pack: error: %s\n%s", message.c_str(), kUsageText);
  return kUsage;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsageText, stderr);
    return kUsage;
  }
  // The first word is the command (or -h, --help, --version).
  if (const std::string first = argv[1]; first.size() > 1 && first[0] == '-' && first != "-h" && first != "--help" &&
                                         first != "--version")
    return usage_error(unknown_command(first));
  enum class Command { None, Info, Validate, Diff } command = Command::None;
  std::vector<std::string> paths;
  bool json = false, quiet = false;
  auto pack_path = [&](const std::string& v) {
    paths.push_back(v);
    return std::string();
  };
  meadow::cli::Args args("meadow-pack");
  args.positionals([](const std::string& v) { return v == "help" ? std::string() : unknown_command(v); });
  meadow::cli::Args& info = args.command("info", [&] { command = Command::Info; });
  info.flag("--json", [&] { json = true; });
  info.positionals(pack_path);
  meadow::cli::Args& validate = args.command("validate", [&] { command = Command::Validate; });
  validate.flag("-q,--quiet", [&] { quiet = true; });
  validate.positionals(pack_path);
  args.command("diff", [&] { command = Command::Diff; }).positionals(pack_path);
  const std::string error = args.parse(argc, argv);
  if (args.help() || std::string_view(argv[1]) == "help") {
    std::printf("%s\n%s", kUsageText, kHelpText);
    return kOk;
  }
  if (args.version()) {
    std::printf("meadow-pack %s (pack format %u)\n", MEADOW_VERSION, kFormatVersion);
    return kOk;
  }
  if (!error.empty()) return usage_error(error);
  switch (command) {
    case Command::Info:
      if (paths.empty()) return usage_error("info needs a pack");
      if (paths.size() > 1) return usage_error("info takes one pack");
      return cmd_info(paths[0], json);
    case Command::Validate:
      if (paths.empty()) return usage_error("validate needs at least one pack");
      return cmd_validate(paths, quiet);
    case Command::Diff:
      if (paths.size() != 2) return usage_error("diff takes two packs");
      return cmd_diff(paths[0], paths[1]);
    case Command::None: break;
  }
  std::fputs(kUsageText, stderr);
  return kUsage;
}
