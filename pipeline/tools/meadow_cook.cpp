// meadow-cook: sources to packs. Parses arguments into CookSettings, calls the cooker library,
// prints its diagnostics and progress, and maps the outcome to an exit code.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>
#include <filesystem>
#include <thread>
#include <vector>
#include <algorithm>

#include "meadow/cli/args.h"
#include "meadow/cli/heap.h"
#include "meadow/cook/cook.h"
#include "meadow/pack/format.h"
#include "meadow/version.h"

namespace {

constexpr int kOk = 0, kBadInput = 1, kUsage = 2, kOutput = 3;

const char* kUsageText =
    "usage: meadow-cook SCENE.json|MODEL.obj|MODEL.gltf|MODEL.glb -o OUT_DIR [options]\n"
    "       meadow-cook --help | --version\n";
const char* kHelpText =
    "Cook a scene description (scene.json) or one model into Meadow packs.\n"
    "\n"
    "A scene gives static.mpk, trees.mpk, balloon.mpk (each when the scene has that group;\n"
    "balloon.mpk holds every rig: the balloon, boats) and scene.mpk; a model gives model.mpk\n"
    "and a scene.mpk that frames it.\n"
    "\n"
    "options:\n"
    "  -o, --out DIR        output folder (created when missing)\n"
    "  -j, --jobs N         worker threads (default: one per core); packs are identical\n"
    "                       for any N\n"
    "      --report FILE    write a JSON report: sizes, vertex cache and overdraw figures,\n"
    "                       LOD triangle counts and errors, texture bytes, time per stage\n"
    "      --depfile FILE   write a Makefile-style list of every input (for build systems)\n"
    "      --stamp FILE     touch FILE after a successful cook; the depfile's target\n"
    "      --only PACK      cook one pack of a scene: static, trees, balloon or scene (the\n"
    "                       scene pack last: it records the others' content hashes); with\n"
    "                       --depfile and --stamp, one build step per pack\n"
    "      --force          cook every pack even when its inputs did not change\n"
    "      --no-compress    store vertices and indices raw instead of meshopt-encoded\n"
    "      --raw-textures   store textures as RGBA8 instead of block-compressed (BC1, BC3,\n"
    "                       BC5): four to eight times the bytes, no encoding loss\n"
    "      --sync           flush each pack to the disk (fsync) before it replaces the old\n"
    "                       one, so it survives a power cut (every write is atomic anyway)\n"
    "      --overdraw-threshold T\n"
    "                       vertex cache efficiency the overdraw optimizer may trade for\n"
    "                       less overdraw on cutout and blended geometry (default 1.05; 1\n"
    "                       keeps the cache order); opaque geometry keeps it always\n"
    "  -q, --quiet          print nothing but errors\n"
    "  -v, --verbose        also print what the cooker decided and the time per stage\n"
    "\n"
    "exit codes: 0 success, 1 bad input, 2 usage error, 3 output or I/O failure\n";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "meadow-cook: error: %s\n%s", msg.c_str(), kUsageText);
  return kUsage;
}

// What the command line asks for.
struct Request {
  meadow::cook::CookSettings st;
  std::string report, depfile, stamp;
  bool quiet = false, verbose = false, jobs_given = false;
};

// Parses the command line into `r`; "" or the usage error.
std::string parse(int argc, char** argv, Request& r, meadow::cli::Args& args) {
  meadow::cook::CookSettings& st = r.st;
  auto file = [](std::string& into) {
    return [&into](const std::string& v) {
      into = v;
      return std::string();
    };
  };
  args.value("-o,--out", "-o needs a folder", [&](const std::string& v) {
    st.out_dir = v;
    return std::string();
  });
  args.value("-j,--jobs", "--jobs needs a number from 1 to 256", [&](const std::string& v) {
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end || n < 1 || n > 256) return std::string("--jobs needs a number from 1 to 256");
    st.jobs = unsigned(n);
    r.jobs_given = true;
    return std::string();
  });
  args.value("--report", "--report needs a file", file(r.report));
  args.value("--depfile", "--depfile needs a file", file(r.depfile));
  args.value("--stamp", "--stamp needs a file", file(r.stamp));
  args.value("--overdraw-threshold", "--overdraw-threshold needs a number from 1 to 3", [&](const std::string& v) {
    char* end = nullptr;
    const double t = std::strtod(v.c_str(), &end);
    if (v.empty() || *end || !(t >= 1.0 && t <= 3.0)) return std::string("--overdraw-threshold needs a number from 1 to 3");
    st.overdraw_threshold = float(t);
    return std::string();
  });
  args.value("--only", "--only needs one of static, trees, balloon, scene", [&](const std::string& v) {
    if (v != "static" && v != "trees" && v != "balloon" && v != "scene")
      return std::string("--only needs one of static, trees, balloon, scene");
    st.only = v;
    return std::string();
  });
  args.flag("--force", [&] { st.force = true; });
  args.flag("--sync", [&] { st.sync = true; });
  args.flag("--no-compress", [&] { st.compress = false; });
  args.flag("--raw-textures", [&] { st.compress_textures = false; });
  args.flag("-q,--quiet", [&] { r.quiet = true; });
  args.flag("-v,--verbose", [&] { r.verbose = true; });
  args.positionals([&](const std::string& v) {
    if (!st.input.empty()) return std::string("more than one input");
    st.input = v;
    return std::string();
  });
  if (std::string e = args.parse(argc, argv); !e.empty()) return e;
  if (args.help() || args.version()) return "";
  if (st.input.empty()) return "no input";
  if (!st.only.empty() && !meadow::cook::is_scene_description(st.input))
    return "--only cooks one pack of a scene description (scene.json), not of a model";
  if (st.out_dir.empty()) return "no output folder (-o DIR)";
  return "";
}

// One line a pack as it is cooked (and with -v what the cooker decided, stage by stage).
void print_pack(const meadow::cook::PackReport& r, bool verbose) {
  if (!r.cooked) {
    std::fprintf(stderr, "up to date  %-12s %10llu bytes\n", r.file.c_str(), static_cast<unsigned long long>(r.bytes));
    return;
  }
  double secs = 0;
  for (const auto& [name, s] : r.stage_seconds) secs += s;
  // Cooked, but to the bytes already there: the file was left alone (an open viewer keeps it).
  std::fprintf(stderr, "%-11s %-12s %10llu bytes  %8llu tris  %5llu batches  %3u textures  %.2f s\n",
               r.rewritten ? "cooked" : "unchanged", r.file.c_str(), static_cast<unsigned long long>(r.bytes),
               static_cast<unsigned long long>(r.geometry.triangles), static_cast<unsigned long long>(r.geometry.batches),
               r.textures, secs);
  if (!verbose) return;
  for (const std::string& n : r.notes) std::fprintf(stderr, "            note: %s\n", n.c_str());
  for (const auto& [name, s] : r.stage_seconds) std::fprintf(stderr, "            %-10s %.3f s\n", name.c_str(), s);
  if (r.geometry.triangles)
    std::fprintf(stderr, "            ACMR %.3f -> %.3f (stored), overdraw %.3f -> %.3f\n", r.mesh.acmr_before,
                 r.geometry.acmr, r.mesh.overdraw_before, r.mesh.overdraw_after);
  for (const auto& t : r.texture_details) {
    char quality[32] = "lossless";
    if (std::isfinite(t.psnr_db)) std::snprintf(quality, sizeof quality, "%.1f dB", t.psnr_db);
    std::fprintf(stderr, "            texture %-22s %-5s %8llu bytes (%.1fx smaller)  %-8s  %-7s %6.1f ms%s\n",
                 t.name.c_str(), t.format.c_str(), static_cast<unsigned long long>(t.bytes),
                 t.bytes ? double(t.rgba8_bytes) / double(t.bytes) : 0.0, quality, t.fit.c_str(), t.encode_ms,
                 t.cached ? " (cached)" : "");
  }
}

// The Makefile-style list of every input (spaces escaped), for `target`. False when it could
// not be written.
bool write_depfile(const std::string& path, const std::string& target, const std::vector<std::filesystem::path>& inputs) {
  std::ofstream f(path);
  f << target << ":";
  for (const auto& p : inputs) {
    std::string esc;
    for (char c : p.string()) {
      if (c == ' ') esc += '\\';
      esc += c;
    }
    f << " \\\n  " << esc;
  }
  f << "\n";
  f.close();
  return bool(f);
}

// The files the cook writes besides its packs: the report, the depfile and the stamp. The
// exit code (kOk, or kOutput with the message printed).
int write_outputs(const Request& request, const meadow::cook::CookResult& result) {
  const meadow::cook::CookSettings& st = request.st;
  if (!request.report.empty()) {
    std::ofstream f(request.report);
    f << meadow::cook::report_json(st, result) << "\n";
    if (!f) {
      std::fprintf(stderr, "%s: error: cannot write the report\n", request.report.c_str());
      return kOutput;
    }
  }
  if (result.status != meadow::cook::CookResult::Status::Ok) return kOk;
  const std::string scene_pack = meadow::pack::pack_file_name(meadow::pack::PackKind::Scene);
  const std::string target = request.stamp.empty() ? (st.out_dir / scene_pack).string() : request.stamp;
  if (!request.depfile.empty() && !write_depfile(request.depfile, target, result.inputs)) {
    std::fprintf(stderr, "%s: error: cannot write the depfile\n", request.depfile.c_str());
    return kOutput;
  }
  if (!request.stamp.empty()) {
    std::ofstream f(request.stamp, std::ios::trunc);
    f << meadow::cook::cooker_version() << "\n";
    if (!f) {
      std::fprintf(stderr, "%s: error: cannot write the stamp file\n", request.stamp.c_str());
      return kOutput;
    }
  }
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  meadow::cli::tune_heap(meadow::cli::Arenas::One);
  Request request;
  meadow::cli::Args args("meadow-cook");
  if (std::string e = parse(argc, argv, request, args); !e.empty()) return usage_error(e);
  if (args.help()) {
    std::printf("%s\n%s", kUsageText, kHelpText);
    return kOk;
  }
  if (args.version()) {
    std::printf("meadow-cook %s (cooker %s, pack format %u)\n", MEADOW_VERSION, meadow::cook::cooker_version(),
                meadow::pack::kFormatVersion);
    return kOk;
  }
  meadow::cook::CookSettings& st = request.st;
  const bool quiet = request.quiet;
  if (!request.jobs_given) st.jobs = std::max(1u, std::thread::hardware_concurrency());
  // Overdraw is measured by rasterizing every mesh: only worth it when someone reads it.
  st.analyze_overdraw = !request.report.empty() || request.verbose;

  if (!quiet && isatty(STDERR_FILENO)) std::fprintf(stderr, "cooking %s ...\r", st.input.c_str());
  meadow::cook::CookResult result = meadow::cook::cook(st, [&](const meadow::cook::PackReport& r) {
    if (!quiet) print_pack(r, request.verbose);
  });
  if (!quiet && result.stale_temporaries_removed > 0)
    std::fprintf(stderr, "removed %zu temporary file%s that an interrupted cook left in %s\n",
                 result.stale_temporaries_removed, result.stale_temporaries_removed == 1 ? "" : "s", st.out_dir.c_str());
  for (const auto& d : result.diags.items()) {
    if (quiet && d.severity != meadow::cook::Diagnostic::Severity::Error) continue;
    std::fprintf(stderr, "%s\n", d.format().c_str());
  }
  if (const int rc = write_outputs(request, result); rc != kOk) return rc;
  switch (result.status) {
    case meadow::cook::CookResult::Status::Ok:
      if (!quiet) std::fprintf(stderr, "done in %.2f s: %s\n", result.seconds, st.out_dir.c_str());
      return kOk;
    case meadow::cook::CookResult::Status::BadInput: return kBadInput;
    case meadow::cook::CookResult::Status::OutputError: return kOutput;
  }
  return kOutput;
}
