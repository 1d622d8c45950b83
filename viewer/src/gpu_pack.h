// A pack on the GPU: its vertex and index buffers, one vertex array per index buffer, its
// batch and material tables as buffers, its textures, and the pack's tables looked up once
// (the draw list reads them for every draw). Owned by the renderer; read by the draw list.
#pragma once

#include <glm/glm.hpp>
#include <map>
#include <memory>
#include <span>
#include <vector>

#include "gl.h"
#include "loader.h"
#include "shader_blocks.h"  // BatchData, MaterialUniforms

namespace meadow::view {

struct GpuGeometry {
  gl::VertexArray vao;
  GLenum index_type = GL_UNSIGNED_SHORT;
};

struct GpuTexture {
  gl::Texture tex;
  // A cutout material's texture on a software renderer: its alpha alone (R8, read as .a),
  // which the depth passes sample instead (runtime/alpha_mask.h); none for the others.
  gl::Texture mask;
  pack::Texture info;
  gl::TextureFormat gl_format;
  int base_level = -1;  // finest mip uploaded so far; -1: none yet
};

struct GpuPack {
  std::unique_ptr<LoadedPack> source;
  pack::PackKind kind;
  std::map<uint32_t, gl::Buffer> buffers;       // by TOC chunk
  std::map<uint32_t, GpuGeometry> geometries;   // by Indices chunk
  gl::Buffer batch_data;
  gl::Buffer material_data;
  GLsizeiptr material_stride = 0;
  std::vector<GpuTexture> textures;
  std::vector<bool> mesh_instanced;  // a mesh some instance places (not drawn by itself)
  std::span<const pack::Batch> batches;
  std::span<const pack::Mesh> meshes;
  std::span<const pack::Material> materials;
  std::span<const pack::Instance> instances;
  // A trees pack's instances' thinning ranks (runtime/thinning.h); empty for other packs.
  std::vector<uint8_t> instance_rank;
  // A trees pack's instances' sway across the ground at the frame's wind 1 (sway_reach, with each
  // tree's own strength; linear in the wind), found once; empty for other packs.
  std::vector<float> instance_sway;
  // World bounds of everything the pack can draw (a balloon pack: its rigs over their whole paths);
  // empty (lo > hi) for a pack that draws nothing.
  glm::vec3 bounds_lo{1e30f}, bounds_hi{-1e30f};

  // The texture a material samples, once its coarsest mip has arrived; null before.
  const GpuTexture* base_texture(uint32_t material) const {
    const uint32_t t = materials[material].base_color_texture;
    return t != pack::kNone && textures[t].base_level >= 0 ? &textures[t] : nullptr;
  }
};

}  // namespace meadow::view
