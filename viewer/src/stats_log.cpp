#include "stats_log.h"

#include <algorithm>

namespace meadow::view {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5))];
}

void StatsLog::record(double frame_cpu_ms, const FrameStats& s) {
  last = s;
  cpu_ms.push_back(frame_cpu_ms);
  for (const PassStats& p : s.passes) {
    if (!pass_gpu_ms.count(p.name)) pass_names.push_back(p.name);
    pass_gpu_ms[p.name].push_back(p.gpu_ms);
    pass_cpu_ms[p.name].push_back(p.cpu_ms);
    pass_fragments[p.name].push_back(double(p.fs_invocations));
  }
  max_draws = std::max(max_draws, s.draw_calls);
  max_tris = std::max(max_tris, s.triangles);
  max_frags = std::max(max_frags, s.fs_invocations);
  max_shaded = std::max(max_shaded, s.fragments_shaded);
  if (!keep_frames) return;
  nlohmann::ordered_json gpu = nlohmann::ordered_json::object(), fills = nlohmann::ordered_json::object();
  for (const PassStats& p : s.passes) {
    gpu[p.name] = p.gpu_ms;
    fills[p.name] = p.fs_invocations;
  }
  per_frame.push_back({{"cpu_ms", frame_cpu_ms},
                       {"fragments_shaded", s.fragments_shaded},
                       {"invocations", s.fs_invocations},
                       {"gpu_ms", std::move(gpu)},
                       {"pass_invocations", std::move(fills)}});
}

nlohmann::ordered_json StatsLog::json(const StatsContext& c) const {
  nlohmann::ordered_json j;
  j["renderer"] = c.renderer;
  j["size"] = {c.width, c.height};
  j["samples"] = c.samples;
  j["frames"] = cpu_ms.size();
  j["frames_drawn"] = drawn;
  j["time_to_first_frame_ms"] = first_frame_ms;
  j["time_to_fully_loaded_ms"] = loaded_ms;
  j["cpu_frame_ms"] = {{"median", percentile(cpu_ms, 0.5)}, {"p95", percentile(cpu_ms, 0.95)}, {"max", percentile(cpu_ms, 1.0)}};
  // Per pass, medians over the frames it ran in: GPU time, and the CPU time spent issuing it.
  // Fragment shader invocations, the driver's count (0 where it has no pipeline statistics):
  // a pass's fill, which unlike its time does not depend on what else the machine is doing.
  nlohmann::ordered_json gpu = nlohmann::ordered_json::object(), cpu = nlohmann::ordered_json::object(),
                         frags = nlohmann::ordered_json::object();
  for (const std::string& name : pass_names) {
    gpu[name] = percentile(pass_gpu_ms.at(name), 0.5);
    cpu[name] = percentile(pass_cpu_ms.at(name), 0.5);
    frags[name] = uint64_t(percentile(pass_fragments.at(name), 0.5));
  }
  j["gpu_ms"] = gpu;
  j["pass_cpu_ms"] = cpu;
  j["pass_fragments"] = frags;
  j["draw_calls"] = {{"last", last.draw_calls}, {"max", max_draws}};
  nlohmann::ordered_json per_pass = nlohmann::ordered_json::object();
  for (const PassStats& p : last.passes) per_pass[p.name] = p.draw_calls;
  j["pass_draw_calls"] = per_pass;  // the last frame's, by pass
  j["triangles"] = {{"last", last.triangles}, {"max", max_tris}};
  j["instances_drawn"] = last.instances;
  j["instance_lods"] = last.instance_lods;  // the last frame's instances by LOD (0 = full detail)
  j["culled"] = last.culled;
  j["thinned"] = last.thinned;  // the last frame's instances left out of dense forests (runtime/thinning.h)
  const double pixels_in_frame = double(c.width) * double(c.height);
  // Shaded: the lighting and sky shaders' own count (what the budget is about). Invocations:
  // the pipeline statistic, prepass included, as the driver counts it (see FrameStats).
  j["fragments"] = {
      {"shaded", {{"last", last.fragments_shaded}, {"max", max_shaded},
                  {"per_pixel", double(last.fragments_shaded) / pixels_in_frame}}},
      {"invocations", {{"last", last.fs_invocations}, {"max", max_frags},
                       {"prepass", last.fs_invocations_prepass},
                       {"per_pixel", double(last.fs_invocations) / pixels_in_frame}}}};
  j["bytes_uploaded"] = c.bytes_uploaded;
  j["peak_rss_bytes"] = c.peak_rss_bytes;
  // Where the camera ended, as C prints it and --camera takes it.
  const glm::vec3 p = c.camera_position, t = c.camera_target;
  j["camera"] = {{"position", {p.x, p.y, p.z}}, {"target", {t.x, t.y, t.z}}};
  // Each counted frame (with --views, one a view): its time, fragments and fills by pass.
  // Lightning: each flash and each clap of thunder, times on the viewer's clock (s).
  if (!storm.is_null() && !storm["flashes"].empty()) j["storm"] = storm;
  j["per_frame"] = per_frame;
  return j;
}

}  // namespace meadow::view
