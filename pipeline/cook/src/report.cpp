// The cook's report as JSON (report_json in cook.h): what every pack holds and cost.
#include <cmath>
#include <nlohmann/json.hpp>

#include "builder.h"

using nlohmann::json;

namespace meadow::cook {

std::string report_json(const CookSettings& st, const CookResult& r) {
  json j;
  j["cooker"] = cooker_version();
  j["input"] = st.input.string();
  j["output"] = st.out_dir.string();
  j["seconds"] = r.seconds;
  j["status"] = r.status == CookResult::Status::Ok ? "ok" : r.status == CookResult::Status::BadInput ? "bad-input" : "output-error";
  json diags = json::array();
  for (const Diagnostic& d : r.diags.items()) diags.push_back(d.format());
  j["diagnostics"] = diags;
  json packs = json::array();
  for (const PackReport& p : r.packs) {
    json pj;
    pj["file"] = p.file;
    pj["cooked"] = p.cooked;
    if (p.cooked) pj["rewritten"] = p.rewritten;
    pj["bytes"] = p.bytes;
    pj["content_hash"] = hex(p.content_hash);
    if (p.cooked) {
      const GeometryStats& g = p.geometry;
      pj["vertices"] = g.vertices;
      pj["triangles"] = g.triangles;
      pj["batches"] = g.batches;
      pj["vertex_bytes"] = g.vertex_bytes;
      pj["index_bytes"] = g.index_bytes;
      pj["bytes_per_vertex"] = g.vertices ? double(g.vertex_bytes) / double(g.vertices) : 0.0;
      pj["bytes_per_triangle"] = g.triangles ? double(g.index_bytes) / double(g.triangles) : 0.0;
      pj["quantized_positions"] = g.quantized_positions;
      pj["index_size"] = g.index32 ? 4 : 2;
      // before: welded source order; optimized: after the optimizers; stored: what the pack
      // holds after quantized vertices were welded once more.
      pj["acmr"] = {{"before", p.mesh.acmr_before}, {"optimized", p.mesh.acmr_after}, {"stored", g.acmr}};
      pj["atvr"] = {{"before", p.mesh.atvr_before}, {"optimized", p.mesh.atvr_after}, {"stored", g.atvr}};
      pj["overdraw"] = {{"before", p.mesh.overdraw_before}, {"after", p.mesh.overdraw_after}};
      pj["welded"] = {{"corners", p.mesh.corners}, {"vertices", p.mesh.vertices}};
      pj["textures"] = p.textures;
      pj["texture_bytes"] = p.texture_bytes;
      json tex = json::array();
      for (const TextureReport& t : p.texture_details) {
        json tj = {{"name", t.name}, {"format", t.format}, {"bytes", t.bytes}, {"rgba8_bytes", t.rgba8_bytes},
                   {"encode_ms", t.encode_ms}};
        if (!t.fit.empty()) tj["fit"] = t.fit;
        // JSON has no infinity: a texture stored as it came has no PSNR to give.
        if (std::isfinite(t.psnr_db)) tj["psnr_db"] = t.psnr_db;
        else tj["psnr_db"] = nullptr;
        if (t.cutout) tj["max_coverage_error"] = t.max_coverage_error;
        if (!t.kept_rgba8.empty()) tj["kept_rgba8"] = t.kept_rgba8;
        if (t.cached) tj["cached"] = true;
        tex.push_back(tj);
      }
      if (!tex.empty()) pj["texture_details"] = tex;
      pj["instances"] = p.instances;
      pj["lights"] = p.lights;
      pj["tour_samples"] = p.tour_samples;
      pj["path_samples"] = p.path_samples;
      json lods = json::object();
      for (const auto& [name, ls] : p.lods) {
        json a = json::array();
        for (const LodReport& l : ls)
          a.push_back({{"lod", l.lod}, {"triangles", l.triangles}, {"error", l.error}, {"sloppy", l.sloppy}, {"far_form", l.far_form}});
        lods[name] = a;
      }
      if (!p.lods.empty()) pj["lods"] = lods;
      pj["notes"] = p.notes;
      json stages = json::object();
      for (const auto& [name, sec] : p.stage_seconds) stages[name] = sec;
      pj["stage_seconds"] = stages;
    }
    packs.push_back(pj);
  }
  j["packs"] = packs;
  return json_text(j, 2);
}

}  // namespace meadow::cook
