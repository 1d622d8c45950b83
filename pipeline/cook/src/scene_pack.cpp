// The scene pack: the lights, the baked tour, the sky (cubemaps and ambient light), the
// settings, the camera's bounds, and the geometry packs it names by content hash. A single
// model gets a scene of its own (scene_for_model).
#include <algorithm>
#include <array>
#include <cmath>

#include "builder.h"
#include "materials.h"

using nlohmann::json;

namespace meadow::cook {

namespace {

void write_lights(const SceneDesc& scene, pack::PackBuilder& pack, Built& b) {
  Stage s(b.report, "lights");
  std::vector<pack::Light> lights;
  for (const LightDesc& d : scene.lights) {
    pack::Light l{};
    l.name = pack.add_string(d.name);
    l.type = uint8_t(d.type);
    l.flags = d.night_only ? pack::kLightNightOnly : 0;
    for (int c = 0; c < 3; ++c) {
      l.color[c] = d.color[c];
      l.position[c] = d.position[c];
    }
    const glm::vec3 dir = glm::length(d.direction) > 0 ? glm::normalize(d.direction) : glm::vec3(0, -1, 0);
    for (int c = 0; c < 3; ++c) l.direction[c] = dir[c];
    l.intensity = d.intensity;
    l.range = d.range;
    l.inner_cone = std::cos(glm::radians(d.inner_cone_deg));
    l.outer_cone = std::cos(glm::radians(d.outer_cone_deg));
    lights.push_back(l);
  }
  if (!lights.empty()) pack.add_table<pack::Light>(lights);
  b.report.lights = lights.size();
}

// Smoke and fire, as an optional chunk: a pack without emitters is the same bytes as before.
void write_emitters(const SceneDesc& scene, pack::PackBuilder& pack) {
  std::vector<pack::Emitter> emitters;
  for (const EmitterDesc& d : scene.emitters) {
    pack::Emitter e{};
    e.name = pack.add_string(d.name);
    e.kind = uint8_t(d.kind);
    for (int c = 0; c < 3; ++c) e.position[c] = d.position[c];
    e.rate = d.rate;
    e.size = d.size;
    emitters.push_back(e);
  }
  if (!emitters.empty()) pack.add_table<pack::Emitter>(emitters, 0);
}

void write_tour(const SceneDesc& scene, pack::PackBuilder& pack, Built& b) {
  Stage s(b.report, "tour");
  // Half-metre spacing, coarser for very long tours (a model in millimetres).
  float length = 0;
  for (size_t i = 1; i < scene.tour.size(); ++i) length += glm::length(scene.tour[i].position - scene.tour[i - 1].position);
  auto tour = bake_tour(scene.tour, scene.tour_speed, std::max(0.5f, length / 2000.0f));
  if (!tour.empty()) pack.add_table<pack::TourSample>(tour);
  b.report.tour_samples = tour.size();
}

// One sky cubemap of the scene: its faces, and what cooking them made.
struct Cube {
  const char* name;  // "sky_day" or "sky_night"
  std::array<TextureRef, 6> refs;
  CachedTexture cooked;
  Diagnostics diags;
  bool ok = false;
};

constexpr uint32_t kSkySize = 1024;

// The day and night cubemaps, side by side (two jobs: encoding is most of the sky's cost),
// each read back from the pack's texture cache when its faces and settings are unchanged.
std::vector<Cube> cook_cubes(const SceneDesc& scene, const CookSettings& st, Built& b) {
  std::vector<Cube> cubes;
  for (int which = 0; which < 2; ++which) {
    const auto& faces = which == 0 ? scene.sky_day : scene.sky_night;
    if (!faces) continue;
    Cube& c = cubes.emplace_back();
    c.name = which == 0 ? "sky_day" : "sky_night";
    for (int f = 0; f < 6; ++f) {
      c.refs[f].path = (*faces)[f];
      c.refs[f].named_in = scene.file.string();
      b.inputs.push_back((*faces)[f]);
    }
  }
  TextureCache cache(texture_cache_of(st, b.report.file), !st.force);
  const EncodeOptions encode = encode_options(st);
  parallel_for(cubes.size(), st.jobs, [&](size_t i) {
    Cube& c = cubes[i];
    for (TextureRef& r : c.refs) r = read_image(r);  // hashed and decoded from the same bytes
    TextureKey key = texture_key("cubemap", encode);
    key.add(c.name).add(double(kSkySize));
    bool keyed = cache.enabled();
    for (const TextureRef& r : c.refs) keyed = keyed && key.add_image(r);
    c.ok = cache.find_or_cook(keyed ? std::optional(key.value()) : std::nullopt, c.cooked, c.diags, [&] {
      if (!cook_cubemap(c.name, c.refs, kSkySize, c.cooked.texture, c.diags)) return false;
      encode_texture(c.cooked.texture, encode);
      return true;
    });
  });
  cache.prune();
  return cubes;
}

void write_sky(const SceneDesc& scene, const CookSettings& st, pack::PackBuilder& pack, Built& b) {
  Stage s(b.report, "sky");
  std::vector<CookedTexture> textures;
  pack::Sky sky{};
  sky.day_cubemap = sky.night_cubemap = pack::kNone;
  for (Cube& c : cook_cubes(scene, st, b)) {
    const bool day = c.name == std::string("sky_day");
    b.diags.append(c.diags);
    if (c.ok) {
      (day ? sky.day_cubemap : sky.night_cubemap) = uint32_t(textures.size());
      textures.push_back(std::move(c.cooked.texture));
    } else {
      b.diags.warn(scene.file.string(), 0, std::string(day ? "day" : "night") +
                                               " sky could not be cooked; the viewer draws a plain gradient");
    }
  }
  for (int c = 0; c < 3; ++c) {
    sky.day_ambient[c] = scene.day_ambient[c];
    sky.night_ambient[c] = scene.night_ambient[c];
    sky.night_sun_color[c] = scene.moon_color[c];
  }
  if (!textures.empty()) write_textures(pack, textures);
  pack.add_row(sky);
  report_textures(b.report, textures);
}

void write_settings(const SceneDesc& scene, pack::PackBuilder& pack) {
  pack::SceneSettings set{};
  for (int c = 0; c < 3; ++c) {
    set.camera_position[c] = scene.camera_position[c];
    set.camera_target[c] = scene.camera_target[c];
    set.fog_color[c] = scene.fog_color[c];
  }
  set.fov_y_degrees = scene.fov_y;
  set.near_plane = scene.near_plane;
  set.far_plane = scene.far_plane;
  set.move_speed = scene.move_speed;
  set.fog_density = scene.fog_density;
  set.fog_density_step = scene.fog_density_step;
  set.fog_enabled = scene.fog_enabled;
  set.rain_enabled = scene.rain_enabled;
  set.rain_drop_count = scene.rain_drops;
  set.rain_speed = scene.rain_speed;
  set.rain_radius = scene.rain_radius;
  set.tour_speed = scene.tour_speed;
  set.start_at_night = scene.start_at_night;
  set.haze_distance = scene.haze_distance;
  pack.add_row(set);
  // Where the free-flight camera may go (a model's scene: no box; a model has no ground).
  pack::CameraBounds cam{};
  if (scene.camera_bounds) {
    for (int c = 0; c < 3; ++c) {
      cam.min[c] = scene.camera_bounds->first[c];
      cam.max[c] = scene.camera_bounds->second[c];
    }
    cam.flags = pack::kCameraBox;
  }
  cam.clearance = scene.camera_clearance;
  pack.add_row(cam);
}

void write_refs(const std::vector<PackReport>& others, pack::PackBuilder& pack) {
  std::vector<pack::PackRef> refs;
  for (const PackReport& r : others) {
    pack::PackRef ref{};
    ref.file = pack.add_string(r.file);
    ref.kind = uint16_t(pack::pack_kind_of_file(r.file).value_or(pack::PackKind::Model));
    ref.content_hash = r.content_hash;
    ref.file_size = r.bytes;
    refs.push_back(ref);
  }
  pack.add_table<pack::PackRef>(refs);
}

}  // namespace

json scene_pack_key_inputs(const SceneDesc* scene, const std::vector<PackReport>& others) {
  json hashes = json::array();
  for (const PackReport& r : others) hashes.push_back({r.file, hex(r.content_hash)});
  return {{"desc", scene ? scene->scene_json : json{{"model", "orbit"}}}, {"packs", hashes}};
}

Built build_scene_pack(const SceneDesc& scene, const std::vector<PackReport>& others, const CookSettings& st) {
  Built b;
  b.report.file = pack::pack_file_name(pack::PackKind::Scene);
  pack::PackBuilder pack(pack::PackKind::Scene);
  write_lights(scene, pack, b);
  write_emitters(scene, pack);
  write_tour(scene, pack, b);
  write_sky(scene, st, pack, b);
  write_settings(scene, pack);
  write_refs(others, pack);
  finish(pack, b);
  return b;
}

// A scene for one model: a sun, a camera that frames it and a tour that circles it.
SceneDesc scene_for_model(const glm::vec3& lo, const glm::vec3& hi) {
  SceneDesc d;
  const glm::vec3 center = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 0.01f);
  const float dist = radius / std::tan(glm::radians(30.0f)) * 1.1f;
  d.camera_position = center + glm::vec3(0.6f, 0.35f, 0.75f) * (dist / glm::length(glm::vec3(0.6f, 0.35f, 0.75f)));
  d.camera_target = center;
  d.near_plane = std::max(dist * 0.002f, 1e-4f);
  d.far_plane = dist * 20.0f;
  d.move_speed = radius;
  d.tour_speed = radius * 0.5f;
  d.fog_density = 0.5f / (dist * 4.0f);
  d.fog_density_step = d.fog_density * 0.25f;
  for (int i = 0; i <= 8; ++i) {
    const float a = float(i) / 8.0f * 6.2831853f;
    d.tour.push_back({center + glm::vec3(std::cos(a) * dist, radius * 0.5f, std::sin(a) * dist), center});
  }
  LightDesc sun;
  sun.name = "Sun";
  sun.type = pack::LightType::Directional;
  sun.color = glm::vec3(1.0f, 0.96f, 0.88f);
  sun.intensity = 3.0f;
  sun.direction = glm::normalize(glm::vec3(-0.4f, -0.8f, -0.45f));
  d.lights.push_back(sun);
  return d;
}

}  // namespace meadow::cook
