// Benchmark: meadow-cook against Debian's gltfpack on the same models, in the same run.
// Prints, per model: cook time, vertex-cache ACMR (16-entry FIFO) and geometry bytes, each as
// a ratio to gltfpack's, and the time of a re-cook with nothing changed as a ratio to the
// full cook. Figures, not assertions: the machine is shared and noisy.
//
//   cook_bench [--runs N] [--jobs N] [--overdraw-threshold T] [--gltfpack PATH] [--meadow-cook PATH] MODEL...
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>


namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double seconds_of(const std::function<bool()>& f, bool& ok) {
  const auto t = Clock::now();
  ok = f();
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Geometry bytes of a GLB that gltfpack wrote: every buffer view except images, counting a
// meshopt-compressed view by its compressed size.
uint64_t glb_geometry_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), {});
  if (b.size() < 20) return 0;
  uint32_t json_len;
  std::memcpy(&json_len, &b[12], 4);
  const auto j = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + json_len);
  std::set<size_t> image_views;
  for (const auto& img : j.value("images", nlohmann::json::array()))
    if (img.contains("bufferView")) image_views.insert(img["bufferView"].get<size_t>());
  uint64_t total = 0;
  const auto views = j.value("bufferViews", nlohmann::json::array());
  for (size_t i = 0; i < views.size(); ++i) {
    if (image_views.count(i)) continue;
    const auto& v = views[i];
    if (v.contains("extensions") && v["extensions"].contains("EXT_meshopt_compression"))
      total += v["extensions"]["EXT_meshopt_compression"]["byteLength"].get<uint64_t>();
    else
      total += v["byteLength"].get<uint64_t>();
  }
  return total;
}

// Triangle-weighted ACMR over every primitive of an uncompressed GLB, read straight from its
// JSON and binary chunks (only index data is needed: images, which gltfpack may leave without
// data when it cannot read a source texture, are never touched). A negative value, with `why`
// set, when it cannot be measured.
double gltf_acmr(const fs::path& p, std::string& why) {
  std::ifstream f(p, std::ios::binary);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), {});
  uint32_t json_len = 0, bin_len = 0;
  if (b.size() >= 20) std::memcpy(&json_len, &b[12], 4);
  const size_t bin_at = 20 + size_t(json_len) + 8;
  if (b.size() < 20 || bin_at > b.size()) {
    why = p.string() + " is not a GLB with a binary chunk";
    return -1;
  }
  std::memcpy(&bin_len, &b[bin_at - 8], 4);
  if (bin_at + bin_len > b.size()) {
    why = p.string() + ": binary chunk runs past the end of the file";
    return -1;
  }
  const auto j = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + json_len, nullptr, false);
  if (j.is_discarded()) {
    why = p.string() + ": JSON chunk does not parse";
    return -1;
  }
  const auto& accessors = j.value("accessors", nlohmann::json::array());
  const auto& views = j.value("bufferViews", nlohmann::json::array());
  double sum = 0, tris = 0;
  for (const auto& mesh : j.value("meshes", nlohmann::json::array()))
    for (const auto& prim : mesh.value("primitives", nlohmann::json::array())) {
      if (!prim.contains("indices") || prim.value("mode", 4) != 4) continue;
      const auto& a = accessors.at(prim["indices"].get<size_t>());
      const auto& v = views.at(a["bufferView"].get<size_t>());
      const int type = a["componentType"].get<int>();
      const size_t size = type == 5125 ? 4 : type == 5123 ? 2 : 1, count = a["count"].get<size_t>();
      const size_t at = v.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0));
      if (at + count * size > bin_len) {
        why = p.string() + ": an index accessor runs past the binary chunk";
        return -1;
      }
      std::vector<uint32_t> idx(count);
      for (size_t i = 0; i < count; ++i) {
        uint32_t x = 0;
        std::memcpy(&x, &b[bin_at + at + i * size], size);
        idx[i] = x;
      }
      const size_t vcount = accessors.at(prim["attributes"]["POSITION"].get<size_t>())["count"].get<size_t>();
      auto s = meshopt_analyzeVertexCache(idx.data(), idx.size(), vcount, 16, 0, 0);
      sum += s.acmr * double(idx.size() / 3);
      tris += double(idx.size() / 3);
    }
  if (tris == 0) why = p.string() + " has no indexed triangles";
  return tris > 0 ? sum / tris : -1;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  unsigned jobs = 1;
  float threshold = 1.05f;
  std::string gltfpack = "gltfpack";
  // By default the meadow-cook built beside this benchmark.
  std::string meadow_cook = (fs::read_symlink("/proc/self/exe").parent_path() / "meadow-cook").string();
  std::vector<fs::path> models;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--jobs" && i + 1 < argc) jobs = unsigned(std::max(1, std::atoi(argv[++i])));
    else if (a == "--overdraw-threshold" && i + 1 < argc) threshold = float(std::atof(argv[++i]));
    else if (a == "--gltfpack" && i + 1 < argc) gltfpack = argv[++i];
    else if (a == "--meadow-cook" && i + 1 < argc) meadow_cook = argv[++i];
    else models.emplace_back(a);
  }
  if (models.empty()) {
    std::fprintf(stderr, "usage: cook_bench [--runs N] [--jobs N] [--overdraw-threshold T] [--gltfpack PATH] [--meadow-cook PATH] MODEL...\n");
    return 2;
  }
  const fs::path work = fs::temp_directory_path() / "meadow_cook_bench";
  fs::remove_all(work);
  fs::create_directories(work);

  std::printf("%-20s %6s %8s %8s %8s %6s %6s %6s %8s %6s %10s %10s %6s %7s\n", "model", "cook s", "no-tex s",
              "gltfpack", "gltfpack", "time", "time", "ACMR", "gltfpack", "ACMR", "geom bytes", "gltfpack", "bytes",
              "recook");
  std::printf("%-20s %6s %8s %8s %8s %6s %6s %6s %8s %6s %10s %10s %6s %7s\n", "", "", "", "-c s", "THP s", "ratio",
              "/THP", "", "", "ratio", "", "-c", "ratio", "/ full");
  for (const fs::path& model : models) {
    const bool scene_json = model.extension() == ".json";
    std::vector<double> ours, ours_geometry, theirs, theirs_huge, recooks;
    nlohmann::json last;
    // meadow-cook is timed as a program, as gltfpack is: start-up and its own heap included.
    const std::string out = (work / "meadow").string();
    const std::string base = "'" + meadow_cook + "' '" + model.string() + "' -o '" + out + "' --jobs " +
                             std::to_string(jobs) + " --overdraw-threshold " + std::to_string(threshold) + " -q";
    const std::string report = (work / "report.json").string();
    for (int r = 0; r < runs; ++r) {
      bool ok = false;
      ours.push_back(seconds_of([&] { return std::system((base + " --force").c_str()) == 0; }, ok));
      if (!ok) {
        std::fprintf(stderr, "%s: meadow-cook failed\n", model.c_str());
        return 1;
      }
      recooks.push_back(seconds_of([&] { return std::system(base.c_str()) == 0; }, ok));
      // The time without the texture stage: gltfpack copies images as they are; meadow-cook
      // decodes, mipmaps and block-compresses them. The round's cook less its texture stages'
      // seconds, which a cook with a report gives (that cook's own time is not used: its report
      // measures ACMR and overdraw, which cost a model without textures half as much again).
      if (std::system((base + " --force --report '" + report + "'").c_str()) != 0) return 1;
      std::ifstream rf(report);
      last = nlohmann::json::parse(rf);
      double tex = 0;
      for (const auto& p : last["packs"])
        for (const auto& [stage, sec] : p["stage_seconds"].items())
          if (stage == "textures" || stage == "sky") tex += sec.get<double>();
      ours_geometry.push_back(ours.back() - tex);
      if (scene_json) continue;  // a whole scene: gltfpack has no equivalent
      // gltfpack as shipped (glibc's default heap), and with glibc's own huge-page heap
      // (glibc.malloc.hugetlb=1: like meadow-cook's tune_heap, though it faults more).
      const std::string cmd = gltfpack + " -i '" + model.string() + "' -o '" + (work / "gp.glb").string() + "' -c >/dev/null 2>&1";
      const std::string shipped = "env -u GLIBC_TUNABLES " + cmd;
      const std::string huge = "env GLIBC_TUNABLES=glibc.malloc.hugetlb=1 " + cmd;
      theirs.push_back(seconds_of([&] { return std::system(shipped.c_str()) == 0; }, ok));
      if (ok) theirs_huge.push_back(seconds_of([&] { return std::system(huge.c_str()) == 0; }, ok));
      if (!ok) {
        std::fprintf(stderr, "%s: gltfpack failed\n", model.c_str());
        return 1;
      }
    }
    if (scene_json) {
      uint64_t bytes = 0;
      for (const auto& p : last["packs"]) bytes += p["bytes"].get<uint64_t>();
      // With packs cooked side by side, their texture stages overlap: wall time minus their sum
      // means nothing, so the figure is left out.
      char no_tex[16] = "-";
      if (jobs == 1) std::snprintf(no_tex, sizeof no_tex, "%.3f", median(ours_geometry));
      std::printf("%-20s %6.3f %8s %8s %8s %6s %6s %6s %8s %6s %10llu %10s %6s %7.4f\n",
                  model.parent_path().filename().string().substr(0, 20).c_str(), median(ours), no_tex, "-",
                  "-", "-", "-", "-", "-", "-", static_cast<unsigned long long>(bytes), "-", "-",
                  median(recooks) / median(ours));
      continue;
    }
    // gltfpack's ACMR, read from its uncompressed output (same optimization, readable).
    const std::string plain = gltfpack + " -i '" + model.string() + "' -o '" + (work / "gp_plain.glb").string() + "' >/dev/null 2>&1";
    if (std::system(plain.c_str()) != 0) return 1;
    std::string acmr_why;
    const double their_acmr = gltf_acmr(work / "gp_plain.glb", acmr_why);
    const uint64_t their_bytes = glb_geometry_bytes(work / "gp.glb");
    const auto& p = last["packs"][0];
    const uint64_t our_bytes = p["vertex_bytes"].get<uint64_t>() + p["index_bytes"].get<uint64_t>();
    const double our_acmr = p["acmr"]["stored"].get<double>();
    const double t_ours = median(ours), t_theirs = median(theirs), t_huge = median(theirs_huge);
    // A figure that could not be measured is printed as "n/a", with the reason below the row.
    char their_acmr_s[16] = "n/a", acmr_ratio_s[16] = "n/a";
    if (their_acmr > 0) {
      std::snprintf(their_acmr_s, sizeof their_acmr_s, "%.3f", their_acmr);
      std::snprintf(acmr_ratio_s, sizeof acmr_ratio_s, "%.3f", our_acmr / their_acmr);
    }
    std::printf("%-20s %6.3f %8.3f %8.3f %8.3f %6.2f %6.2f %6.3f %8s %6s %10llu %10llu %6.3f %7.4f\n",
                model.filename().string().substr(0, 20).c_str(), t_ours, median(ours_geometry), t_theirs, t_huge,
                median(ours_geometry) / t_theirs, median(ours_geometry) / t_huge,
                our_acmr, their_acmr_s, acmr_ratio_s,
                static_cast<unsigned long long>(our_bytes), static_cast<unsigned long long>(their_bytes),
                double(our_bytes) / double(their_bytes), median(recooks) / t_ours);
    if (their_acmr <= 0) std::printf("%-20s   (gltfpack's ACMR not measured: %s)\n", "", acmr_why.c_str());
  }
  std::printf("(meadow-cook with --jobs %u, overdraw threshold %.2f)\n", jobs, double(threshold));
  std::printf("(medians of %d runs; ratios are meadow-cook / gltfpack; time ratio uses the time without the\n"
              " texture stage (the cook's time less the texture stages' seconds that a cook with --report gives);\n"
              " /THP compares with gltfpack given glibc's huge-page heap (hugetlb=1)\n"
              " (gltfpack copies images unprocessed); geometry bytes are vertex + index\n"
              " streams, gltfpack's its non-image buffer views as compressed; recook is a cook with nothing\n"
              " changed, over the full cook)\n", runs);
  return 0;
}
