// The row checks of the pack's tables: one function per table kind, run in the order
// Validator::tables() lists them, and the references between tables and chunks.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>

#include "validator.h"

namespace meadow::pack::detail {

namespace {

uint32_t max_mips(uint32_t w, uint32_t h) {
  uint32_t m = std::max(w, h), n = 1;
  while (m > 1) {
    m >>= 1;
    ++n;
  }
  return n;
}

// The checks most rows share, and the words of their messages.
bool range_ok(uint64_t first, uint64_t count, uint64_t size) { return first + count <= size; }
bool none_or_below(uint32_t index, uint64_t size) { return index == kNone || index < size; }
bool flags_known(uint32_t flags, uint32_t known) { return !(flags & ~known); }
// "3 of 7": an index and the size of what it indexes.
std::string of(uint64_t index, uint64_t size) {
  return std::to_string(index) + " of " + std::to_string(size);
}
// "[4, +2) of 7": a range of rows and the size of the table it lies in.
std::string range_of(uint64_t first, uint64_t count, uint64_t size) {
  return "[" + std::to_string(first) + ", +" + std::to_string(count) + ") of " +
         std::to_string(size);
}

}  // namespace

// Returns the error (its kind, "TABLE row R: MESSAGE", the chunk and the offset of `field` in
// row R) when `cond` fails. A macro so that the message is built only for a row at fault.
#define MEADOW_CHECK(cond, kind, T, K, row, field, msg)                                       \
  do {                                                                                       \
    if (!(cond))                                                                             \
      return fail(ErrorKind::kind, std::string(chunk_kind_name(uint32_t(K))) + " row " +     \
                                       std::to_string(row) + ": " + (msg),                    \
                  chunk_of(K), field_offset<T>(K, row, offsetof(T, field)));                  \
  } while (0)

Status Validator::tables() {
  // Each entry may rely on what the entries before it checked: Batches on the Indices chunks'
  // Vertices, TextureData on the Textures rows, a Sky on its cubemaps.
  static constexpr Status (Validator::*kChecks[])() = {
      &Validator::check_vertex_layouts,
      &Validator::check_geometry_chunks,
      &Validator::check_batches,
      &Validator::check_meshes,
      &Validator::check_materials,
      &Validator::check_textures,
      &Validator::check_texture_data,
      &Validator::check_texture_mips_complete,
      &Validator::check_instances,
      &Validator::check_lights,
      &Validator::check_emitters,
      &Validator::check_tour,
      &Validator::check_path_samples,
      &Validator::check_paths,
      &Validator::check_sky,
      &Validator::check_settings,
      &Validator::check_camera_bounds,
      &Validator::check_ground,
      &Validator::check_pack_refs,
  };

  for (auto check : kChecks)
    if (Status s = (this->*check)(); !s) return s;
  return {};
}

Status Validator::check_vertex_layouts() {
  const auto layouts = rows<VertexLayout>(ChunkKind::VertexLayouts);
  for (size_t r = 0; r < layouts.size(); ++r) {
    const VertexLayout& l = layouts[r];
    constexpr auto K = ChunkKind::VertexLayouts;
    MEADOW_CHECK(l.stride > 0 && l.stride <= kMaxVertexStride, BadStride, VertexLayout, K, r,
                 stride, "vertex stride " + std::to_string(l.stride));
    MEADOW_CHECK(l.attribute_count >= 1 && l.attribute_count <= kMaxVertexAttributes, BadValue,
                 VertexLayout, K, r, attribute_count,
                 std::to_string(l.attribute_count) + " attributes");
    uint32_t seen = 0;
    for (uint32_t a = 0; a < kMaxVertexAttributes; ++a) {
      const VertexAttribute& at = l.attributes[a];
      if (a >= l.attribute_count) {
        MEADOW_CHECK(at.semantic == 0 && at.format == 0 && at.offset == 0, BadValue,
                     VertexLayout, K, r, attributes, "unused attribute slot is not zero");
        continue;
      }
      MEADOW_CHECK(at.semantic <= kSemanticMax, BadEnum, VertexLayout, K, r, attributes,
                   "unknown attribute semantic " + std::to_string(at.semantic));
      MEADOW_CHECK(at.format <= kAttributeFormatMax, BadEnum, VertexLayout, K, r, attributes,
                   "unknown attribute format " + std::to_string(at.format));
      MEADOW_CHECK(!(seen & (1u << at.semantic)), BadValue, VertexLayout, K, r, attributes,
                   "attribute semantic " + std::to_string(at.semantic) + " appears twice");
      seen |= 1u << at.semantic;
      MEADOW_CHECK(at.offset + attribute_format_size(AttributeFormat(at.format)) <= l.stride,
                   BadValue, VertexLayout, K, r, attributes,
                   "attribute at offset " + std::to_string(at.offset) +
                       " runs past the vertex stride");
    }
    MEADOW_CHECK(seen & (1u << uint8_t(Semantic::Position)), BadValue, VertexLayout, K, r,
                 attributes, "layout has no position attribute");
  }
  return {};
}

// Vertices and indices refer to layouts and to each other.
Status Validator::check_geometry_chunks() {
  const auto layouts = rows<VertexLayout>(ChunkKind::VertexLayouts);
  for (uint32_t i = 0; i < toc_.size(); ++i) {
    const ChunkEntry& e = toc_[i];
    if (e.kind == uint32_t(ChunkKind::Vertices)) {
      if (e.param0 >= layouts.size())
        return fail(ErrorKind::BadReference,
                    "Vertices chunk refers to vertex layout " + of(e.param0, layouts.size()), i,
                    entry_offset(i, offsetof(ChunkEntry, param0)));
      if (layouts[e.param0].stride != e.stride)
        return fail(ErrorKind::BadStride,
                    "Vertices chunk stride " + std::to_string(e.stride) +
                        " differs from its layout's " + std::to_string(layouts[e.param0].stride),
                    i, entry_offset(i, offsetof(ChunkEntry, stride)));
    } else if (e.kind == uint32_t(ChunkKind::Indices)) {
      if (e.param0 >= toc_.size() || toc_[e.param0].kind != uint32_t(ChunkKind::Vertices))
        return fail(ErrorKind::BadReference,
                    "Indices chunk refers to chunk " + std::to_string(e.param0) +
                        ", which is not a Vertices chunk",
                    i, entry_offset(i, offsetof(ChunkEntry, param0)));
    }
  }
  return {};
}

Status Validator::check_batches() {
  const auto materials = rows<Material>(ChunkKind::Materials);
  const auto batches = rows<Batch>(ChunkKind::Batches);
  for (size_t r = 0; r < batches.size(); ++r) {
    const Batch& b = batches[r];
    constexpr auto K = ChunkKind::Batches;
    MEADOW_CHECK(b.index_chunk < toc_.size() &&
                     toc_[b.index_chunk].kind == uint32_t(ChunkKind::Indices),
                 BadReference, Batch, K, r, index_chunk,
                 "index chunk " + std::to_string(b.index_chunk) + " is not an Indices chunk");
    const uint64_t n = toc_[b.index_chunk].count;
    MEADOW_CHECK(range_ok(b.first_index, b.index_count, n), BadReference, Batch, K, r,
                 index_count,
                 "index range [" + std::to_string(b.first_index) + ", +" +
                     std::to_string(b.index_count) + ") exceeds the chunk's " +
                     std::to_string(n) + " indices");
    MEADOW_CHECK(b.first_index % 3 == 0 && b.index_count % 3 == 0, BadValue, Batch, K, r,
                 first_index, "index range does not cover whole triangles");
    MEADOW_CHECK(b.material < materials.size(), BadReference, Batch, K, r, material,
                 "material " + of(b.material, materials.size()));
    MEADOW_CHECK(b.lod < kMaxLods, BadValue, Batch, K, r, lod, "LOD " + std::to_string(b.lod));
    MEADOW_CHECK(finite(&b.lod_error, 1) && b.lod_error >= 0, BadValue, Batch, K, r, lod_error,
                 "LOD error is negative or not finite");
    MEADOW_CHECK(bounds_ok(b.bounds), BadValue, Batch, K, r, bounds,
                 "bounds are empty or not finite");
    MEADOW_CHECK(finite(b.quant_offset, 3) && finite(b.quant_scale, 3) &&
                     finite(b.uv_offset, 2) && finite(b.uv_scale, 2),
                 BadValue, Batch, K, r, quant_offset, "quantization is not finite");
    MEADOW_CHECK(b.base_vertex < toc_[toc_[b.index_chunk].param0].count || b.index_count == 0,
                 BadReference, Batch, K, r, base_vertex,
                 "base vertex " + std::to_string(b.base_vertex) + " is past the vertex chunk");
    MEADOW_CHECK(b.reserved == 0, BadValue, Batch, K, r, reserved, "reserved field is not zero");
  }
  return {};
}

Status Validator::check_meshes() {
  const auto batches = rows<Batch>(ChunkKind::Batches);
  const auto meshes = rows<Mesh>(ChunkKind::Meshes);
  for (size_t r = 0; r < meshes.size(); ++r) {
    const Mesh& m = meshes[r];
    constexpr auto K = ChunkKind::Meshes;
    MEADOW_CHECK(string_ok(m.name), BadString, Mesh, K, r, name, "name is not a string");
    MEADOW_CHECK(range_ok(m.first_batch, m.batch_count, batches.size()) && m.batch_count > 0,
                 BadReference, Mesh, K, r, first_batch,
                 "batch range " + range_of(m.first_batch, m.batch_count, batches.size()));
    MEADOW_CHECK(m.lod_count >= 1 && m.lod_count <= kMaxLods, BadValue, Mesh, K, r, lod_count,
                 std::to_string(m.lod_count) + " LODs");
    bool lods_ok = true;
    for (uint32_t k = m.first_batch; k < m.first_batch + m.batch_count; ++k) {
      if (batches[k].lod >= m.lod_count || (k > m.first_batch && batches[k].lod < batches[k - 1].lod))
        lods_ok = false;
    }
    MEADOW_CHECK(lods_ok, BadValue, Mesh, K, r, lod_count,
                 "batch LODs are not ascending within the mesh's LOD count");
    MEADOW_CHECK(bounds_ok(m.bounds), BadValue, Mesh, K, r, bounds,
                 "bounds are empty or not finite");
  }
  return {};
}

Status Validator::check_materials() {
  const auto textures = rows<Texture>(ChunkKind::Textures);
  const auto materials = rows<Material>(ChunkKind::Materials);
  for (size_t r = 0; r < materials.size(); ++r) {
    const Material& m = materials[r];
    constexpr auto K = ChunkKind::Materials;
    MEADOW_CHECK(string_ok(m.name), BadString, Material, K, r, name, "name is not a string");
    for (uint32_t t : {m.base_color_texture, m.normal_texture, m.specular_texture})
      MEADOW_CHECK(none_or_below(t, textures.size()), BadReference, Material, K, r,
                   base_color_texture, "texture " + of(t, textures.size()));
    MEADOW_CHECK(m.alpha_mode <= kAlphaModeMax, BadEnum, Material, K, r, alpha_mode,
                 "unknown alpha mode " + std::to_string(m.alpha_mode));
    MEADOW_CHECK(flags_known(m.flags, kKnownMaterialFlags), BadEnum, Material, K, r, flags,
                 "unknown flags " + hex(m.flags));
    MEADOW_CHECK(finite(m.base_color, 4) && finite(m.emissive, 3) &&
                     finite(&m.specular_strength, 3),
                 BadValue, Material, K, r, base_color, "a factor is not finite");
    MEADOW_CHECK(m.alpha_cutoff >= 0 && m.alpha_cutoff <= 1, BadValue, Material, K, r,
                 alpha_cutoff, "alpha cutoff outside [0, 1]");
    MEADOW_CHECK(m.reserved0 == 0 && m.reserved1 == 0, BadValue, Material, K, r, reserved0,
                 "reserved field is not zero");
  }
  return {};
}

// Also sizes the map from each texture's faces and mips to their TextureData chunks, which
// check_texture_data() fills.
Status Validator::check_textures() {
  const auto textures = rows<Texture>(ChunkKind::Textures);
  mips_.assign(textures.size(), {});
  for (size_t r = 0; r < textures.size(); ++r) {
    const Texture& t = textures[r];
    constexpr auto K = ChunkKind::Textures;
    MEADOW_CHECK(string_ok(t.name), BadString, Texture, K, r, name, "name is not a string");
    MEADOW_CHECK(t.format <= kTextureFormatMax, BadEnum, Texture, K, r, format,
                 "unknown texture format " + std::to_string(t.format));
    MEADOW_CHECK(flags_known(t.flags, kKnownTextureFlags), BadEnum, Texture, K, r, flags,
                 "unknown flags " + hex(t.flags));
    MEADOW_CHECK(t.width >= 1 && t.width <= kMaxTextureSize && t.height >= 1 &&
                     t.height <= kMaxTextureSize,
                 BadValue, Texture, K, r, width,
                 "size " + std::to_string(t.width) + "x" + std::to_string(t.height));
    const bool cube = t.flags & kTextureCubemap;
    MEADOW_CHECK(t.face_count == (cube ? kCubeFaces : 1u), BadValue, Texture, K, r, face_count,
                 std::to_string(t.face_count) + " faces");
    MEADOW_CHECK(!cube || t.width == t.height, BadValue, Texture, K, r, width,
                 "cubemap faces are not square");
    MEADOW_CHECK(t.mip_count >= 1 && t.mip_count <= max_mips(t.width, t.height), BadValue,
                 Texture, K, r, mip_count, std::to_string(t.mip_count) + " mips");
    const TextureFormat tf = TextureFormat(t.format);
    MEADOW_CHECK(!(t.flags & kTextureSrgb) || tf == TextureFormat::RGBA8 || tf == TextureFormat::BC1 ||
                     tf == TextureFormat::BC3,
                 BadValue, Texture, K, r, flags, std::string(texture_format_name(t.format)) + " has no sRGB form");
    MEADOW_CHECK(t.reserved == 0, BadValue, Texture, K, r, reserved, "reserved field is not zero");
    mips_[r].assign(size_t(t.face_count) * t.mip_count, kNone);
  }
  return {};
}

// Each TextureData chunk holds one face's mip of a texture, whole, and no other chunk holds it.
Status Validator::check_texture_data() {
  const auto textures = rows<Texture>(ChunkKind::Textures);
  for (uint32_t i = 0; i < toc_.size(); ++i) {
    const ChunkEntry& e = toc_[i];
    if (e.kind != uint32_t(ChunkKind::TextureData)) continue;
    const uint32_t face = e.param1 >> 16, mip = e.param1 & 0xFFFF;
    if (e.param0 >= textures.size())
      return fail(ErrorKind::BadReference,
                  "TextureData chunk refers to texture " + of(e.param0, textures.size()), i,
                  entry_offset(i, offsetof(ChunkEntry, param0)));
    const Texture& t = textures[e.param0];
    if (face >= t.face_count || mip >= t.mip_count)
      return fail(ErrorKind::BadReference,
                  "TextureData chunk holds face " + std::to_string(face) + " mip " +
                      std::to_string(mip) + " of a texture with " +
                      std::to_string(t.face_count) + " faces and " +
                      std::to_string(t.mip_count) + " mips",
                  i, entry_offset(i, offsetof(ChunkEntry, param1)));
    const TextureFormat format = TextureFormat(t.format);
    const uint32_t block = texture_block_bytes(format);
    const uint64_t blocks = mip_blocks(format, t.width, t.height, mip);
    const char* unit = texture_format_compressed(format) ? " blocks" : " texels";
    if (e.stride != block || e.count != blocks)
      return fail(ErrorKind::BadStride,
                  "TextureData for texture " + std::to_string(e.param0) + " mip " +
                      std::to_string(mip) + " holds " + std::to_string(e.count) + unit + " of " +
                      std::to_string(e.stride) + " bytes, expected " + std::to_string(blocks) +
                      " of " + std::to_string(block),
                  i, entry_offset(i, offsetof(ChunkEntry, count)));
    uint32_t& slot = mips_[e.param0][size_t(face) * t.mip_count + mip];
    if (slot != kNone)
      return fail(ErrorKind::DuplicateChunk,
                  "texture " + std::to_string(e.param0) + " face " + std::to_string(face) +
                      " mip " + std::to_string(mip) + " is stored twice",
                  i, entry_offset(i, offsetof(ChunkEntry, param1)));
    slot = i;
  }
  return {};
}

Status Validator::check_texture_mips_complete() {
  const auto textures = rows<Texture>(ChunkKind::Textures);
  for (size_t r = 0; r < mips_.size(); ++r)
    for (size_t s = 0; s < mips_[r].size(); ++s)
      if (mips_[r][s] == kNone) {
        const uint32_t mc = textures[r].mip_count;
        return fail(ErrorKind::MissingData,
                    "texture " + std::to_string(r) + " has no data for face " +
                        std::to_string(s / mc) + " mip " + std::to_string(s % mc),
                    chunk_of(ChunkKind::Textures),
                    field_offset<Texture>(ChunkKind::Textures, r, 0));
      }
  return {};
}

Status Validator::check_instances() {
  const auto meshes = rows<Mesh>(ChunkKind::Meshes);
  const auto instances = rows<Instance>(ChunkKind::Instances);
  for (size_t r = 0; r < instances.size(); ++r) {
    const Instance& in = instances[r];
    constexpr auto K = ChunkKind::Instances;
    MEADOW_CHECK(in.mesh < meshes.size(), BadReference, Instance, K, r, mesh,
                 "mesh " + of(in.mesh, meshes.size()));
    MEADOW_CHECK(in.reserved == 0, BadValue, Instance, K, r, reserved,
                 "reserved field is not zero");
    MEADOW_CHECK(finite(in.transform, 12) && finite(in.params, 4), BadValue, Instance, K, r,
                 transform, "transform or parameters not finite");
    MEADOW_CHECK(bounds_ok(in.bounds), BadValue, Instance, K, r, bounds,
                 "bounds are empty or not finite");
  }
  return {};
}

Status Validator::check_lights() {
  const auto lights = rows<Light>(ChunkKind::Lights);
  for (size_t r = 0; r < lights.size(); ++r) {
    const Light& l = lights[r];
    constexpr auto K = ChunkKind::Lights;
    MEADOW_CHECK(string_ok(l.name), BadString, Light, K, r, name, "name is not a string");
    MEADOW_CHECK(l.type <= kLightTypeMax, BadEnum, Light, K, r, type,
                 "unknown light type " + std::to_string(l.type));
    MEADOW_CHECK(finite(l.color, 3) && finite(&l.intensity, 1) && finite(l.position, 3) &&
                     finite(&l.range, 1) && finite(l.direction, 3) && finite(&l.inner_cone, 2),
                 BadValue, Light, K, r, color, "a value is not finite");
    MEADOW_CHECK(l.type == uint8_t(LightType::Directional) || l.range > 0, BadValue, Light, K,
                 r, range, "a point or spot light needs a positive range");
    MEADOW_CHECK((l.flags & ~kLightFlagsKnown) == 0, BadValue, Light, K, r, flags,
                 "unknown light flags " + std::to_string(l.flags & ~kLightFlagsKnown));
    MEADOW_CHECK(l.reserved1 == 0 && l.reserved2[0] == 0 && l.reserved2[1] == 0 && l.reserved2[2] == 0,
                 BadValue, Light, K, r, reserved1, "reserved field is not zero");
  }
  return {};
}

Status Validator::check_emitters() {
  const auto emitters = rows<Emitter>(ChunkKind::Emitters);
  for (size_t r = 0; r < emitters.size(); ++r) {
    const Emitter& e = emitters[r];
    constexpr auto K = ChunkKind::Emitters;
    MEADOW_CHECK(string_ok(e.name), BadString, Emitter, K, r, name, "name is not a string");
    MEADOW_CHECK(e.kind <= kEmitterKindMax, BadEnum, Emitter, K, r, kind,
                 "unknown emitter kind " + std::to_string(e.kind));
    MEADOW_CHECK(finite(e.position, 3), BadValue, Emitter, K, r, position, "position is not finite");
    MEADOW_CHECK(e.rate > 0 && e.rate <= kMaxEmitterRate && e.size > 0 && e.size <= kMaxEmitterSize, BadValue,
                 Emitter, K, r, rate, "rate or size out of range");
    MEADOW_CHECK(e.reserved0[0] == 0 && e.reserved0[1] == 0 && e.reserved0[2] == 0 && e.reserved1 == 0, BadValue,
                 Emitter, K, r, reserved0, "reserved field is not zero");
  }
  return {};
}

Status Validator::check_tour() {
  const auto tour = rows<TourSample>(ChunkKind::Tour);
  for (size_t r = 0; r < tour.size(); ++r) {
    const TourSample& s = tour[r];
    constexpr auto K = ChunkKind::Tour;
    MEADOW_CHECK(finite(s.position, 4) && finite(s.target, 4), BadValue, TourSample, K, r,
                 position, "a value is not finite");
    MEADOW_CHECK(r == 0 || (s.arc_length >= tour[r - 1].arc_length &&
                            s.time >= tour[r - 1].time),
                 BadValue, TourSample, K, r, arc_length, "arc length or time decreases");
  }
  return {};
}

Status Validator::check_path_samples() {
  const auto samples = rows<PathSample>(ChunkKind::PathSamples);
  for (size_t r = 0; r < samples.size(); ++r) {
    MEADOW_CHECK(finite(samples[r].position, 7) && samples[r].reserved == 0, BadValue,
                 PathSample, ChunkKind::PathSamples, r, position,
                 "a value is not finite or reserved is not zero");
  }
  return {};
}

Status Validator::check_paths() {
  const auto meshes = rows<Mesh>(ChunkKind::Meshes);
  const auto samples = rows<PathSample>(ChunkKind::PathSamples);
  const auto paths = rows<AnimationPath>(ChunkKind::Paths);
  for (size_t r = 0; r < paths.size(); ++r) {
    const AnimationPath& p = paths[r];
    constexpr auto K = ChunkKind::Paths;
    MEADOW_CHECK(string_ok(p.name), BadString, AnimationPath, K, r, name,
                 "name is not a string");
    MEADOW_CHECK(range_ok(p.first_sample, p.sample_count, samples.size()) && p.sample_count > 0,
                 BadReference, AnimationPath, K, r, first_sample,
                 "sample range " + range_of(p.first_sample, p.sample_count, samples.size()));
    MEADOW_CHECK(std::isfinite(p.sample_rate) && p.sample_rate > 0, BadValue, AnimationPath, K,
                 r, sample_rate, "sample rate is not positive");
    MEADOW_CHECK(flags_known(p.flags, kKnownPathFlags), BadEnum, AnimationPath, K, r, flags,
                 "unknown flags " + hex(p.flags));
    MEADOW_CHECK(none_or_below(p.mesh, meshes.size()), BadReference, AnimationPath, K, r, mesh,
                 "mesh " + of(p.mesh, meshes.size()));
    MEADOW_CHECK(p.reserved[0] == 0 && p.reserved[1] == 0, BadValue, AnimationPath, K, r,
                 reserved, "reserved field is not zero");
  }
  return {};
}

Status Validator::check_sky() {
  const auto sky = rows<Sky>(ChunkKind::Sky);
  if (sky.empty()) return {};
  const auto textures = rows<Texture>(ChunkKind::Textures);
  const Sky& s = sky[0];
  constexpr auto K = ChunkKind::Sky;
  for (uint32_t t : {s.day_cubemap, s.night_cubemap})
    MEADOW_CHECK(t == kNone || (t < textures.size() && (textures[t].flags & kTextureCubemap)),
                 BadReference, Sky, K, 0, day_cubemap,
                 "texture " + std::to_string(t) + " is not a cubemap of this pack");
  MEADOW_CHECK(finite(s.day_ambient, 9) && s.reserved == 0, BadValue, Sky, K, 0, day_ambient,
               "a value is not finite or reserved is not zero");
  return {};
}

Status Validator::check_settings() {
  const auto set = rows<SceneSettings>(ChunkKind::Settings);
  if (set.empty()) return {};
  const SceneSettings& s = set[0];
  constexpr auto K = ChunkKind::Settings;
  MEADOW_CHECK(finite(s.camera_position, 15) && finite(&s.rain_speed, 3), BadValue,
               SceneSettings, K, 0, camera_position, "a value is not finite");
  MEADOW_CHECK(s.fov_y_degrees > 0 && s.fov_y_degrees < 180, BadValue, SceneSettings, K, 0,
               fov_y_degrees, "field of view outside (0, 180) degrees");
  MEADOW_CHECK(s.near_plane > 0 && s.far_plane > s.near_plane, BadValue, SceneSettings, K, 0,
               near_plane, "near and far planes are not 0 < near < far");
  MEADOW_CHECK(std::isfinite(s.haze_distance) && s.haze_distance >= 0, BadValue, SceneSettings, K, 0, haze_distance,
               "haze distance is not a finite number of metres >= 0");
  bool zero = true;
  for (uint32_t v : s.reserved) zero &= v == 0;
  MEADOW_CHECK(zero, BadValue, SceneSettings, K, 0, reserved, "reserved field is not zero");
  return {};
}

Status Validator::check_camera_bounds() {
  const auto cam = rows<CameraBounds>(ChunkKind::CameraBounds);
  if (cam.empty()) return {};
  const CameraBounds& c = cam[0];
  constexpr auto K = ChunkKind::CameraBounds;
  MEADOW_CHECK(flags_known(c.flags, kKnownCameraFlags), BadEnum, CameraBounds, K, 0, flags,
               "unknown flags " + hex(c.flags));
  MEADOW_CHECK(finite(c.min, 3) && finite(c.max, 3), BadValue, CameraBounds, K, 0, min,
               "a bound is not finite");
  const bool box = c.flags & kCameraBox;
  MEADOW_CHECK(!box || (c.min[0] <= c.max[0] && c.min[1] <= c.max[1] && c.min[2] <= c.max[2]),
               BadValue, CameraBounds, K, 0, min, "the box's min is above its max");
  MEADOW_CHECK(box || (c.min[0] == 0 && c.min[1] == 0 && c.min[2] == 0 && c.max[0] == 0 &&
                       c.max[1] == 0 && c.max[2] == 0),
               BadValue, CameraBounds, K, 0, min, "a box without the box flag");
  MEADOW_CHECK(std::isfinite(c.clearance) && c.clearance >= 0, BadValue, CameraBounds, K, 0,
               clearance, "clearance is negative or not finite");
  return {};
}

// A GroundGrid and its GroundHeights come together or not at all.
Status Validator::check_ground() {
  const auto grid = rows<GroundGrid>(ChunkKind::GroundGrid);
  const int64_t hc = chunk_of(ChunkKind::GroundHeights);
  if (grid.empty() != (hc == Error::kNoChunk))
    return fail(ErrorKind::MissingData,
                grid.empty() ? "GroundHeights chunk without a GroundGrid"
                             : "GroundGrid without its GroundHeights chunk",
                grid.empty() ? hc : chunk_of(ChunkKind::GroundGrid),
                grid.empty() ? toc_[hc].offset : toc_[chunk_of(ChunkKind::GroundGrid)].offset);
  if (grid.empty()) return {};
  const GroundGrid& g = grid[0];
  constexpr auto K = ChunkKind::GroundGrid;
  MEADOW_CHECK(g.columns >= 2 && g.columns <= kMaxGroundSamples && g.rows >= 2 &&
                   g.rows <= kMaxGroundSamples,
               BadValue, GroundGrid, K, 0, columns,
               std::to_string(g.columns) + "x" + std::to_string(g.rows) +
                   " samples (2 to " + std::to_string(kMaxGroundSamples) + " a side)");
  // The far corner must be finite too: origin + cell_size * (samples - 1).
  const float far_x = g.origin[0] + g.cell_size * float(g.columns - 1);
  const float far_z = g.origin[1] + g.cell_size * float(g.rows - 1);
  MEADOW_CHECK(finite(g.origin, 2) && std::isfinite(g.cell_size) && g.cell_size > 0 &&
                   std::isfinite(far_x) && std::isfinite(far_z),
               BadValue, GroundGrid, K, 0, origin, "origin or cell size is not finite and positive");
  MEADOW_CHECK(std::isfinite(g.min_height) && std::isfinite(g.max_height) &&
                   g.min_height <= g.max_height,
               BadValue, GroundGrid, K, 0, min_height, "height range is not finite and ordered");
  MEADOW_CHECK(g.reserved == 0, BadValue, GroundGrid, K, 0, reserved, "reserved field is not zero");
  return check_ground_heights(g);
}

// One sample per grid point, each a height within the grid's range or kNoGround.
Status Validator::check_ground_heights(const GroundGrid& g) {
  const int64_t hc = chunk_of(ChunkKind::GroundHeights);
  const ChunkEntry& e = toc_[hc];
  if (e.count != uint64_t(g.columns) * g.rows)
    return fail(ErrorKind::BadStride,
                "GroundHeights holds " + std::to_string(e.count) + " samples, its grid " +
                    std::to_string(uint64_t(g.columns) * g.rows),
                hc, entry_offset(uint32_t(hc), offsetof(ChunkEntry, count)));
  const uint8_t* p = bytes_.data() + e.offset;
  for (uint64_t i = 0; i < e.count; ++i) {
    float h;
    std::memcpy(&h, p + 4 * i, 4);
    if (h == kNoGround) continue;
    if (!(std::isfinite(h) && h >= g.min_height && h <= g.max_height))
      return fail(ErrorKind::BadValue,
                  "GroundHeights sample " + std::to_string(i) +
                      " is neither a height within the grid's range nor 'no ground'",
                  hc, e.offset + 4 * i);
  }
  return {};
}

Status Validator::check_pack_refs() {
  const auto refs = rows<PackRef>(ChunkKind::PackRefs);
  for (size_t r = 0; r < refs.size(); ++r) {
    const PackRef& p = refs[r];
    constexpr auto K = ChunkKind::PackRefs;
    MEADOW_CHECK(string_ok(p.file) && p.file.offset != 0, BadString, PackRef, K, r, file,
                 "file name is missing");
    // A file beside the scene pack, by its plain name: no folder, no way out of the folder.
    const std::string_view name(strings_.data() + p.file.offset);
    MEADOW_CHECK(name.find('/') == std::string_view::npos && name != "." && name != "..", BadString,
                 PackRef, K, r, file, "file name '" + std::string(name) + "' is not a plain file name");
    MEADOW_CHECK(p.kind >= kPackKindMin && p.kind <= kPackKindMax, BadEnum, PackRef, K, r,
                 kind, "unknown pack kind " + std::to_string(p.kind));
    MEADOW_CHECK(p.reserved0 == 0, BadValue, PackRef, K, r, reserved0,
                 "reserved field is not zero");
  }
  return {};
}

#undef MEADOW_CHECK

}  // namespace meadow::pack::detail
