#include "sample_pack.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace meadow::test {

using namespace pack;

SampleGeometry make_grid(uint32_t n) {
  SampleGeometry g;
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      SampleVertex v{};
      v.position[0] = float(x);
      v.position[1] = 0.25f * float((x * 7 + y * 3) % 5);
      v.position[2] = float(y);
      v.normal[0] = 0;
      v.normal[1] = 127;
      v.uv[0] = uint16_t(x * 65535 / (n - 1));
      v.uv[1] = uint16_t(y * 65535 / (n - 1));
      g.vertices.push_back(v);
    }
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      uint32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      g.indices.insert(g.indices.end(), {a, c, b, b, c, d});
    }
  return g;
}

PackBuilder make_sample_builder(PackKind kind) {
  PackBuilder b(kind);
  const SampleGeometry g = make_grid(6);

  VertexLayout layout{};
  layout.stride = sizeof(SampleVertex);
  layout.attribute_count = 3;
  layout.attributes[0] = {uint8_t(Semantic::Position), uint8_t(AttributeFormat::Float32x3), 0};
  layout.attributes[1] = {uint8_t(Semantic::Normal), uint8_t(AttributeFormat::Snorm8x4), 12};
  layout.attributes[2] = {uint8_t(Semantic::TexCoord0), uint8_t(AttributeFormat::Unorm16x2), 16};
  b.add_row(layout);

  const auto* vb = reinterpret_cast<const uint8_t*>(g.vertices.data());
  uint32_t vchunk = b.add_vertices({vb, g.vertices.size() * sizeof(SampleVertex)},
                                   sizeof(SampleVertex), 0, Codec::MeshoptVertex)
                        .value();
  uint32_t ichunk = b.add_indices(g.indices, 2, vchunk, Codec::MeshoptIndex).value();
  // A coarse LOD: the four corners.
  std::vector<uint32_t> coarse = {0, 30, 5, 5, 30, 35};
  uint32_t rchunk = b.add_indices(coarse, 4, vchunk, Codec::Raw).value();

  Aabb box{{0, 0, 0}, {5, 1, 5}};
  Batch lod0{};
  lod0.index_chunk = ichunk;
  lod0.index_count = uint32_t(g.indices.size());
  lod0.material = 0;
  lod0.bounds = box;
  lod0.quant_scale[0] = lod0.quant_scale[1] = lod0.quant_scale[2] = 1;
  lod0.uv_scale[0] = lod0.uv_scale[1] = 1;
  Batch lod1 = lod0;
  lod1.index_chunk = rchunk;
  lod1.index_count = 6;
  lod1.material = 1;
  lod1.lod = 1;
  lod1.lod_error = 0.05f;
  const Batch batches[] = {lod0, lod1};
  b.add_table<Batch>(batches);

  Mesh mesh{b.add_string("grid"), 0, 2, 2, box};
  b.add_row(mesh);

  Material leaf{};
  leaf.name = b.add_string("leaves");
  leaf.base_color_texture = 0;
  leaf.normal_texture = kNone;
  leaf.specular_texture = kNone;
  leaf.base_color[0] = leaf.base_color[1] = leaf.base_color[2] = leaf.base_color[3] = 1;
  leaf.specular_strength = 0.2f;
  leaf.shininess = 16;
  leaf.alpha_cutoff = 0.5f;
  leaf.alpha_mode = uint8_t(AlphaMode::Cutout);
  leaf.flags = kMaterialDoubleSided | kMaterialCutoutInferred;
  Material plain = leaf;
  plain.name = b.add_string("plaster");
  plain.base_color_texture = kNone;
  plain.alpha_mode = uint8_t(AlphaMode::Opaque);
  plain.flags = 0;
  const Material materials[] = {leaf, plain};
  b.add_table<Material>(materials);

  // Block-compressed, as the cooker writes them: mips under 4x4 texels still take one block.
  Texture tex{b.add_string("leaves.png"), 4, 4, 3, 1, uint8_t(TextureFormat::BC3),
              kTextureSrgb | kTextureCutoutCoverage, 0};
  Texture cube{b.add_string("sky_day"), 2, 2, 2, 6, uint8_t(TextureFormat::BC1),
               kTextureSrgb | kTextureCubemap, 0};
  const Texture textures[] = {tex, cube};
  b.add_table<Texture>(textures);
  for (uint32_t mip = 0; mip < 3; ++mip) {
    std::vector<uint8_t> block(16);
    for (size_t i = 0; i < block.size(); ++i) block[i] = uint8_t(i * 37 + mip * 11);
    b.add_texture_mip(0, 0, mip, block, 16);
  }
  for (uint32_t face = 0; face < 6; ++face)
    for (uint32_t mip = 0; mip < 2; ++mip) {
      std::vector<uint8_t> block(8, uint8_t(40 * face + mip));
      b.add_texture_mip(1, face, mip, block, 8);
    }

  std::vector<Instance> instances;
  for (uint32_t i = 0; i < 3; ++i) {
    Instance in{};
    in.mesh = 0;
    const float t[12] = {1, 0, 0, float(10 * i), 0, 1, 0, 0, 0, 0, 1, float(-3 * int(i))};
    std::memcpy(in.transform, t, sizeof t);
    in.bounds = {{float(10 * i), 0, float(-3 * int(i))}, {float(10 * i) + 5, 1, float(-3 * int(i)) + 5}};
    in.params[0] = 0.7f * float(i);
    in.params[1] = 1;
    instances.push_back(in);
  }
  b.add_table<Instance>(instances);

  std::vector<Light> lights;
  Light sun{};
  sun.name = b.add_string("Sun");
  sun.type = uint8_t(LightType::Directional);
  sun.color[0] = 1; sun.color[1] = 0.95f; sun.color[2] = 0.85f;
  sun.intensity = 3;
  sun.direction[0] = -0.4f; sun.direction[1] = -0.8f; sun.direction[2] = -0.45f;
  lights.push_back(sun);
  const char* names[] = {"Campfire", "BarnLamp", "StreetLampL", "StreetLampR"};
  for (int i = 0; i < 4; ++i) {
    Light p{};
    p.name = b.add_string(names[i]);
    p.type = uint8_t(LightType::Point);
    p.color[0] = 1; p.color[1] = 0.5f + 0.1f * float(i); p.color[2] = 0.2f * float(i);
    p.intensity = 8;
    p.position[0] = float(-10 + 5 * i); p.position[1] = 2; p.position[2] = 3;
    p.range = 12;
    if (i >= 2) p.flags = kLightNightOnly;  // the street lamps
    lights.push_back(p);
  }
  b.add_table<Light>(lights);

  std::vector<TourSample> tour;
  for (int i = 0; i < 10; ++i) {
    TourSample s{};
    s.position[0] = 27.0f - 3.0f * float(i); s.position[1] = 8; s.position[2] = -3.5f;
    s.arc_length = 3.0f * float(i);
    s.target[1] = 2;
    s.time = 0.5f * float(i);
    tour.push_back(s);
  }
  b.add_table<TourSample>(tour);

  std::vector<PathSample> samples;
  for (int i = 0; i < 8; ++i) {
    PathSample s{};
    s.position[0] = std::cos(float(i) * 0.785f) * 20; s.position[1] = 25;
    s.position[2] = std::sin(float(i) * 0.785f) * 20;
    s.rotation[3] = 1;
    samples.push_back(s);
  }
  AnimationPath path{b.add_string("balloon_flight"), 0, 8, 2.0f, kPathLoops | kPathSways, 0, {0, 0}};
  b.add_row(path);
  b.add_table<PathSample>(samples);

  Sky sky{};
  sky.day_cubemap = 1;
  sky.night_cubemap = kNone;
  sky.day_ambient[0] = sky.day_ambient[1] = sky.day_ambient[2] = 0.3f;
  b.add_row(sky);

  SceneSettings set{};
  set.camera_position[0] = 27; set.camera_position[1] = 8; set.camera_position[2] = -3.5f;
  set.camera_target[1] = 2;
  set.fov_y_degrees = 60; set.near_plane = 0.1f; set.far_plane = 500;
  set.move_speed = 5;
  set.fog_color[0] = set.fog_color[1] = set.fog_color[2] = 0.7f;
  set.fog_density = 0.02f; set.fog_density_step = 0.005f;
  set.rain_drop_count = 4000; set.rain_speed = 12; set.rain_radius = 30;
  set.tour_speed = 4;
  b.add_row(set);

  PackRef ref{b.add_string("static.mpk"), uint16_t(PackKind::Static), 0, 0x1234abcdULL, 4096};
  b.add_row(ref);

  CameraBounds cam{{-48, -5, -48}, {48, 95, 48}, 1.5f, kCameraBox};
  b.add_row(cam);
  // A 4x3 ground sloping along x, with no ground under its last sample.
  GroundGrid grid{{-6, -4}, 4, 4, 3, 0.5f, 2.0f, 0};
  std::vector<float> heights;
  for (uint32_t r = 0; r < grid.rows; ++r)
    for (uint32_t c = 0; c < grid.columns; ++c) heights.push_back(0.5f + 0.5f * float(c));
  heights.back() = kNoGround;
  b.add_ground(grid, heights);
  return b;
}

std::vector<uint8_t> make_sample_pack() { return make_sample_builder().serialize(); }

ChunkEntry entry(const std::vector<uint8_t>& bytes, uint32_t chunk) {
  return read_at<ChunkEntry>(bytes, sizeof(FileHeader) + chunk * sizeof(ChunkEntry));
}
void set_entry(std::vector<uint8_t>& bytes, uint32_t chunk, const ChunkEntry& e) {
  write_at(bytes, sizeof(FileHeader) + chunk * sizeof(ChunkEntry), e);
}

void reseal(std::vector<uint8_t>& bytes) {
  if (bytes.size() < sizeof(FileHeader)) return;
  auto h = read_at<FileHeader>(bytes, 0);
  const uint64_t max_entries = (bytes.size() - sizeof(FileHeader)) / sizeof(ChunkEntry);
  for (uint32_t i = 0; i < std::min<uint64_t>(h.toc_count, max_entries); ++i) {
    ChunkEntry e = entry(bytes, i);
    if (e.offset <= bytes.size() && e.stored_size <= bytes.size() - e.offset) {
      e.checksum = hash_bytes(std::span(bytes).subspan(e.offset, e.stored_size));
      set_entry(bytes, i, e);
    }
  }
  h.content_hash = content_hash(bytes);
  write_at(bytes, 0, h);
}

}  // namespace meadow::test
