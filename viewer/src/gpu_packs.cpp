#include "gpu_packs.h"

#include <algorithm>
#include <cstring>
#include <glm/gtc/type_ptr.hpp>

#include "draw_list.h"
#include "interface.h"
#include "runtime/alpha_mask.h"
#include "runtime/canopy.h"
#include "runtime/thinning.h"
#include "shader_sources.h"

namespace meadow::view {

namespace {

bool setup_attribute(GLuint vao, GLuint location, const pack::VertexAttribute& a) {
  using pack::AttributeFormat;
  GLint size = 0;
  GLenum type = GL_FLOAT;
  GLboolean norm = GL_FALSE;
  switch (AttributeFormat(a.format)) {
    case AttributeFormat::Float32x2: size = 2; break;
    case AttributeFormat::Float32x3: size = 3; break;
    case AttributeFormat::Float32x4: size = 4; break;
    case AttributeFormat::Unorm16x2: size = 2; type = GL_UNSIGNED_SHORT; norm = GL_TRUE; break;
    case AttributeFormat::Unorm16x4: size = 4; type = GL_UNSIGNED_SHORT; norm = GL_TRUE; break;
    case AttributeFormat::Snorm16x2: size = 2; type = GL_SHORT; norm = GL_TRUE; break;
    case AttributeFormat::Snorm8x4: size = 4; type = GL_BYTE; norm = GL_TRUE; break;
    case AttributeFormat::Unorm8x4: size = 4; type = GL_UNSIGNED_BYTE; norm = GL_TRUE; break;
  }
  if (!size) return false;
  // The shaders read positions as vec3, normals and UVs as vec2: GL drops the rest.
  glVertexArrayAttribFormat(vao, location, size, type, norm, a.offset);
  glVertexArrayAttribBinding(vao, location, 0);
  glEnableVertexArrayAttrib(vao, location);
  return true;
}

}  // namespace

void GpuPacks::set(const std::string& key, std::unique_ptr<LoadedPack> loaded) {
  remove(key);
  GpuPack g;
  g.kind = loaded->pack.kind();
  make_geometry(g, *loaded);
  make_tables(g, loaded->pack);
  make_textures(g, loaded->pack, key);
  look_up(g, loaded->pack);
  g.source = std::move(loaded);
  packs_.emplace(key, std::move(g));
}

// The vertex and index buffers, and a vertex array for each index buffer.
void GpuPacks::make_geometry(GpuPack& g, LoadedPack& source) {
  const pack::Pack& p = source.pack;
  const auto layouts = p.table<pack::VertexLayout>();

  for (uint32_t i = 0; i < p.chunks().size(); ++i) {
    const pack::ChunkEntry& e = p.chunks()[i];
    if (e.kind != uint32_t(pack::ChunkKind::Vertices) && e.kind != uint32_t(pack::ChunkKind::Indices)) continue;
    const std::vector<uint8_t>* bytes = source.decoded_chunk(i);
    g.buffers.emplace(i, gl::make_buffer(GLsizeiptr(bytes->size()), bytes->data(), 0));
    bytes_uploaded_ += bytes->size();
  }
  // The GL has its copy: the decoded geometry is not needed again (a reload decodes anew).
  source.decoded.clear();
  source.decoded.shrink_to_fit();
  for (uint32_t i = 0; i < p.chunks().size(); ++i) {
    const pack::ChunkEntry& e = p.chunks()[i];
    if (e.kind != uint32_t(pack::ChunkKind::Indices)) continue;
    const pack::ChunkEntry& ve = p.chunks()[e.param0];
    const pack::VertexLayout& layout = layouts[ve.param0];
    GpuGeometry geo;
    geo.vao = gl::make_vertex_array();
    geo.index_type = e.stride == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT;
    const GLuint vao = geo.vao.id();
    glVertexArrayVertexBuffer(vao, 0, g.buffers.at(e.param0).id(), 0, layout.stride);
    for (uint32_t a = 0; a < layout.attribute_count; ++a) {
      const pack::VertexAttribute& at = layout.attributes[a];
      switch (pack::Semantic(at.semantic)) {
        case pack::Semantic::Position: setup_attribute(vao, MEADOW_ATTR_POSITION, at); break;
        case pack::Semantic::Normal: setup_attribute(vao, MEADOW_ATTR_NORMAL, at); break;
        case pack::Semantic::TexCoord0: setup_attribute(vao, MEADOW_ATTR_UV, at); break;
        default: break;  // tangents and colours: not used by this renderer
      }
    }
    for (GLuint k = 0; k < 3; ++k) {
      glVertexArrayAttribFormat(vao, MEADOW_ATTR_XFORM0 + k, 4, GL_FLOAT, GL_FALSE, k * 16);
      glVertexArrayAttribBinding(vao, MEADOW_ATTR_XFORM0 + k, 1);
      glEnableVertexArrayAttrib(vao, MEADOW_ATTR_XFORM0 + k);
    }
    glVertexArrayAttribIFormat(vao, MEADOW_ATTR_BATCH, 1, GL_UNSIGNED_INT, offsetof(InstanceRecord, batch));
    glVertexArrayAttribBinding(vao, MEADOW_ATTR_BATCH, 1);
    glEnableVertexArrayAttrib(vao, MEADOW_ATTR_BATCH);
    glVertexArrayAttribFormat(vao, MEADOW_ATTR_WIND, 2, GL_FLOAT, GL_FALSE, offsetof(InstanceRecord, wind_phase));
    glVertexArrayAttribBinding(vao, MEADOW_ATTR_WIND, 1);
    glEnableVertexArrayAttrib(vao, MEADOW_ATTR_WIND);
    glVertexArrayBindingDivisor(vao, 1, 1);
    glVertexArrayElementBuffer(vao, g.buffers.at(i).id());
    g.geometries.emplace(i, std::move(geo));
  }

}

// Each batch's dequantization and crown, and each material's uniforms, as buffers.
void GpuPacks::make_tables(GpuPack& g, const pack::Pack& p) {
  const auto batches = p.table<pack::Batch>();
  const auto materials = p.table<pack::Material>();
  std::vector<BatchData> bd(std::max<size_t>(batches.size(), 1));
  // The reader has checked every batch's material index.
  const std::vector<BatchCrown> crowns = batch_crowns(g.kind, p.table<pack::Mesh>(), batches, materials);
  for (size_t b = 0; b < batches.size(); ++b) {
    const pack::Batch& s = batches[b];
    bd[b].quant_offset = glm::make_vec3(s.quant_offset);
    bd[b].quant_scale = glm::make_vec3(s.quant_scale);
    bd[b].uv_offset = glm::make_vec2(s.uv_offset);
    bd[b].uv_scale = glm::make_vec2(s.uv_scale);
    if (crowns[b].part != CrownPart::None) {
      bd[b].canopy_center = crowns[b].box.center;
      bd[b].is_crown = int(crowns[b].part);
      bd[b].canopy_inv_extent = glm::vec2(crowns[b].box.inv_radius, crowns[b].box.inv_half_height);
    }
  }
  g.batch_data = gl::make_buffer(GLsizeiptr(bd.size() * sizeof(BatchData)), bd.data(), 0);

  g.material_stride = (GLsizeiptr(sizeof(MaterialUniforms)) + ubo_align_ - 1) / ubo_align_ * ubo_align_;
  std::vector<uint8_t> md(std::max<size_t>(materials.size(), 1) * size_t(g.material_stride), 0);
  for (size_t m = 0; m < materials.size(); ++m) {
    const pack::Material& s = materials[m];
    MaterialUniforms u{};
    u.base_color = glm::make_vec4(s.base_color);
    u.emissive = glm::make_vec3(s.emissive);
    u.specular_strength = s.specular_strength;
    u.shininess = s.shininess;
    u.alpha_cutoff = s.alpha_cutoff;
    u.alpha_mode = int(s.alpha_mode);
    // 1 once the base texture has a mip (upload_mip sets it), so that until then the material
    // shows its flat colour.
    u.textured = 0;
    std::memcpy(md.data() + m * size_t(g.material_stride), &u, sizeof u);
  }
  g.material_data = gl::make_buffer(GLsizeiptr(md.size()), md.data(), GL_DYNAMIC_STORAGE_BIT);

}

// The textures, allocated, their mips queued (smallest first over every pack).
void GpuPacks::make_textures(GpuPack& g, const pack::Pack& p, const std::string& key) {
  const auto textures = p.table<pack::Texture>();
  // The textures a cutout material samples, which get an alpha mask (a software renderer's).
  std::vector<bool> cutout(textures.size(), false);
  for (const pack::Material& m : p.table<pack::Material>())
    if (alpha_masks_ && m.alpha_mode == uint8_t(pack::AlphaMode::Cutout) && m.base_color_texture < textures.size())
      cutout[m.base_color_texture] = true;
  for (size_t k = 0; k < textures.size(); ++k) {
    const pack::Texture& t = textures[k];
    GpuTexture gt;
    gt.info = t;
    const bool cube = t.flags & pack::kTextureCubemap;
    gt.tex = gl::make_texture(cube ? GL_TEXTURE_CUBE_MAP : GL_TEXTURE_2D);
    gt.gl_format = gl::texture_format(pack::TextureFormat(t.format), t.flags & pack::kTextureSrgb);
    glTextureStorage2D(gt.tex.id(), t.mip_count, gt.gl_format.internal, GLsizei(t.width), GLsizei(t.height));
    glTextureParameteri(gt.tex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(gt.tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    const GLint wrap = cube ? GL_CLAMP_TO_EDGE : GL_REPEAT;
    glTextureParameteri(gt.tex.id(), GL_TEXTURE_WRAP_S, wrap);
    glTextureParameteri(gt.tex.id(), GL_TEXTURE_WRAP_T, wrap);
    if (cube) glTextureParameteri(gt.tex.id(), GL_TEXTURE_CUBE_MAP_SEAMLESS, GL_TRUE);
    if (anisotropy_ > 1.0f && !cube) glTextureParameterf(gt.tex.id(), GL_TEXTURE_MAX_ANISOTROPY, anisotropy_);
    if (cutout[k] && !cube && has_alpha_mask(pack::TextureFormat(t.format))) {
      gt.mask = gl::make_texture(GL_TEXTURE_2D);
      glTextureStorage2D(gt.mask.id(), t.mip_count, GL_R8, GLsizei(t.width), GLsizei(t.height));
      // Filtered and wrapped only by the sampler each depth pass binds on its unit.
      glTextureParameteri(gt.mask.id(), GL_TEXTURE_SWIZZLE_A, GL_RED);
    }
    g.textures.push_back(std::move(gt));
  }
  for (uint32_t t = 0; t < g.textures.size(); ++t) {
    const pack::Texture& info = g.textures[t].info;
    for (uint32_t mip = 0; mip < info.mip_count; ++mip) {
      const pack::TextureFormat f = pack::TextureFormat(info.format);
      const uint64_t bytes =
          pack::mip_blocks(f, info.width, info.height, mip) * pack::texture_block_bytes(f) * info.face_count;
      mip_jobs_.push_back({key, t, mip, bytes});
    }
  }
  // Smallest mips first, over every texture: everything gets blurry colour at once, then sharpens.
  std::stable_sort(mip_jobs_.begin(), mip_jobs_.end(), [](const MipJob& a, const MipJob& b) { return a.bytes < b.bytes; });

}

// The tables the draw lists read for every draw, and the pack's bounds.
void GpuPacks::look_up(GpuPack& g, const pack::Pack& p) const {
  g.batches = p.table<pack::Batch>();
  g.meshes = p.table<pack::Mesh>();
  g.materials = p.table<pack::Material>();
  g.instances = p.table<pack::Instance>();
  g.mesh_instanced.assign(g.meshes.size(), false);
  for (const pack::Instance& in : g.instances) g.mesh_instanced[in.mesh] = true;
  g.instance_rank.clear();
  if (g.kind == pack::PackKind::Trees && thinning_) g.instance_rank = thinning_ranks(g.instances);
  g.instance_sway.clear();
  if (g.kind == pack::PackKind::Trees)
    for (const pack::Instance& in : g.instances) g.instance_sway.push_back(sway_reach(g.meshes[in.mesh].bounds.max[1], in.params[1]));
  auto grow = [&](const glm::vec3& lo, const glm::vec3& hi) {
    g.bounds_lo = glm::min(g.bounds_lo, lo);
    g.bounds_hi = glm::max(g.bounds_hi, hi);
  };
  for (const pack::Instance& in : g.instances) grow(glm::make_vec3(in.bounds.min), glm::make_vec3(in.bounds.max));
  for (size_t m = 0; m < g.meshes.size(); ++m) {
    if (g.mesh_instanced[m]) continue;
    for (uint32_t b = g.meshes[m].first_batch; b < g.meshes[m].first_batch + g.meshes[m].batch_count; ++b)
      grow(glm::make_vec3(g.batches[b].bounds.min), glm::make_vec3(g.batches[b].bounds.max));
  }
  if (g.kind == pack::PackKind::Balloon && g.bounds_lo.x <= g.bounds_hi.x) {
    // The rigs move: the largest rig's modelled reach around every point of every path.
    const float reach = glm::length(glm::max(glm::abs(g.bounds_lo), glm::abs(g.bounds_hi)));
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const pack::PathSample& ps : p.table<pack::PathSample>()) {
      lo = glm::min(lo, glm::make_vec3(ps.position) - reach);
      hi = glm::max(hi, glm::make_vec3(ps.position) + reach);
    }
    if (lo.x <= hi.x) {
      g.bounds_lo = lo;
      g.bounds_hi = hi;
    }
  }
}

std::optional<pack::PackKind> GpuPacks::remove(const std::string& key) {
  const auto it = packs_.find(key);
  if (it == packs_.end()) return std::nullopt;
  const pack::PackKind kind = it->second.kind;
  packs_.erase(it);
  std::erase_if(mip_jobs_, [&](const MipJob& j) { return j.pack == key; });
  return kind;
}

std::vector<std::string> GpuPacks::keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, p] : packs_) keys.push_back(key);
  return keys;
}

void GpuPacks::upload_mip(GpuPack& p, uint32_t t, uint32_t mip) {
  GpuTexture& gt = p.textures[t];
  const pack::Texture& info = gt.info;
  const GLsizei w = GLsizei(pack::mip_extent(info.width, mip)), h = GLsizei(pack::mip_extent(info.height, mip));
  const bool cube = info.flags & pack::kTextureCubemap;
  for (uint32_t face = 0; face < info.face_count; ++face) {
    const auto chunk = p.source->pack.texture_mip(t, face, mip);
    const auto data = p.source->pack.stored(*chunk);
    // Straight from the pack as read: block-compressed mips as stored, plain ones as texels.
    const gl::TextureFormat& f = gt.gl_format;
    if (f.compressed && cube)
      glCompressedTextureSubImage3D(gt.tex.id(), GLint(mip), 0, 0, GLint(face), w, h, 1, f.internal, GLsizei(data.size()),
                                    data.data());
    else if (f.compressed)
      glCompressedTextureSubImage2D(gt.tex.id(), GLint(mip), 0, 0, w, h, f.internal, GLsizei(data.size()), data.data());
    else if (cube)
      glTextureSubImage3D(gt.tex.id(), GLint(mip), 0, 0, GLint(face), w, h, 1, f.format, GL_UNSIGNED_BYTE, data.data());
    else
      glTextureSubImage2D(gt.tex.id(), GLint(mip), 0, 0, w, h, f.format, GL_UNSIGNED_BYTE, data.data());
    if (gt.mask.id() != 0) {
      // Rows of single bytes: the renderer unpacks at an alignment of 1.
      const std::vector<uint8_t> alpha = alpha_mask_of(pack::TextureFormat(info.format), data, uint32_t(w), uint32_t(h));
      if (!alpha.empty()) glTextureSubImage2D(gt.mask.id(), GLint(mip), 0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, alpha.data());
    }
    bytes_uploaded_ += data.size();
    // The GL copied the texels before returning: the pack's pages of them can go.
    p.source->pack.release(*chunk);
  }
  if (gt.base_level < 0) {  // the texture's first mip: the materials that use it start sampling it
    const decltype(MaterialUniforms::textured) textured = 1;
    for (size_t m = 0; m < p.materials.size(); ++m)
      if (p.materials[m].base_color_texture == t)
        glNamedBufferSubData(p.material_data.id(), GLintptr(m) * p.material_stride + GLintptr(offsetof(MaterialUniforms, textured)),
                             sizeof textured, &textured);
  }
  // Mips arrive coarse to fine: sample only from the finest one present.
  if (gt.base_level < 0 || GLint(mip) < gt.base_level) {
    gt.base_level = GLint(mip);
    glTextureParameteri(gt.tex.id(), GL_TEXTURE_BASE_LEVEL, gt.base_level);
    if (gt.mask.id() != 0) glTextureParameteri(gt.mask.id(), GL_TEXTURE_BASE_LEVEL, gt.base_level);
  }
}

uint64_t GpuPacks::upload(uint64_t budget) {
  uint64_t spent = 0;
  size_t done = 0;
  while (done < mip_jobs_.size() && (spent == 0 || spent + mip_jobs_[done].bytes <= budget)) {
    const MipJob& j = mip_jobs_[done];
    upload_mip(packs_.at(j.pack), j.texture, j.mip);
    spent += j.bytes;
    ++done;
  }
  mip_jobs_.erase(mip_jobs_.begin(), mip_jobs_.begin() + long(done));
  return spent;
}

}  // namespace meadow::view
