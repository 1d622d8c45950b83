// Mesh processing: weld, optimize (vertex cache, overdraw, vertex fetch), simplify for LODs,
// quantize, and lay batches out in one vertex and one index stream per pack.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "meadow/pack/format.h"
#include "meadow/pack/writer.h"

namespace meadow::cook {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec2 uv;
};
static_assert(sizeof(Vertex) == 32);

// Triangles with per-corner or shared vertices, in the space the pack will hold them in.
struct Triangles {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  bool has_normals = true;  // false: normals are computed (smooth, area-weighted)
};

// What the optimization did, measured with meshoptimizer's analyzers (16-entry FIFO cache).
struct MeshStats {
  uint64_t corners = 0;   // vertices before welding
  uint64_t vertices = 0;  // after welding
  uint64_t triangles = 0;
  uint64_t dropped_triangles = 0;  // with a non-finite corner
  double acmr_before = 0, acmr_after = 0;  // vertex shader runs per triangle
  double atvr_before = 0, atvr_after = 0;  // vertex shader runs per vertex
  double overdraw_before = 0, overdraw_after = 0;
  void accumulate(const MeshStats& other);  // triangle-weighted
};

struct ProcessedMesh {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  MeshStats stats;
  bool fifo_order = false;  // the kept vertex cache order is the 16-entry FIFO candidate's, not meshopt's general one
};

struct ProcessOptions {
  float overdraw_threshold = 1.05f;
  // The figures only the report shows: overdraw before and after, ACMR and ATVR before.
  bool measure_report = true;
  // When > 0, attributes are first snapped to the grid they will be stored on (positions at
  // this coarsest step): vertices that would be stored alike are welded before optimizing.
  float position_step = 0.001f;
  // Positions on the world's grid of position_step (a power of two metres) rather than on one
  // fitted to this mesh's box: tiles that share an edge then store its vertices alike, so no
  // crack opens between them. (Vertices are on that grid already: cook snaps them.)
  bool world_grid = false;
  // Make the two candidate vertex cache orders on two threads (for a mesh whose optimizing
  // would otherwise leave other threads idle); the result is the same.
  bool parallel_orders = false;
};

// Welds identical corners, computes missing normals, then optimizes for the vertex cache,
// overdraw and vertex fetch, in that order.
ProcessedMesh process_mesh(Triangles in, const ProcessOptions& options = {});

// Splits a mesh into pieces of at most `max_vertices` vertices each (for 16-bit indices),
// keeping the optimized triangle order. A mesh that needs no split is moved into the result.
std::vector<ProcessedMesh> split_mesh(ProcessedMesh mesh, size_t max_vertices = 65535);

struct Lod {
  std::vector<uint32_t> indices;  // into the LOD 0 vertices
  float error = 0;                // relative to the mesh extent, as meshoptimizer reports it
  bool sloppy = false;            // meshopt_simplifySloppy was needed to reach the target
};
// A simplified index buffer: at most `target_ratio` of the triangles, within `max_error`.
Lod simplify_lod(const ProcessedMesh& mesh, float target_ratio, float max_error);

// One vertex range with its LODs, all drawn with one material.
struct BatchGroup {
  uint32_t mesh = 0;  // index into the pack's Meshes table
  uint32_t material = 0;
  std::vector<Vertex> vertices;
  std::vector<Lod> lods;  // lods[0] is full detail
  // The coarsest position step this group may be stored with (metres); 0: write_geometry's.
  // Far tiles of a large world allow a coarser one than the ground under the camera.
  float position_step = 0;
  bool world_grid = false;  // positions stored on the world's grid of position_step (ProcessOptions)
};

struct GeometryStats {
  uint64_t vertices = 0, triangles = 0, batches = 0;
  // Of the stored LOD 0 index buffers, after the final weld of quantized vertices:
  // what the GPU will see. Triangle-weighted (ACMR) and vertex-weighted (ATVR).
  double acmr = 0, atvr = 0;
  uint64_t vertex_bytes = 0, index_bytes = 0;  // stored, after any compression
  bool quantized_positions = false;
  bool index32 = false;
};

// Lays out every group in one Vertices and one Indices chunk, and writes the VertexLayouts,
// Vertices, Indices, Batches and Meshes chunks. Positions are 16-bit within each group's
// bounds unless a group is too large for millimetre precision; normals oct-encoded 8-bit;
// UVs 16-bit within each group's UV range. `mesh_names` gives the Meshes table.
// `max_step` is the coarsest position quantization step allowed (metres for scenes; a model in
// unknown units passes a fraction of its own size). Groups are encoded on up to `jobs` threads;
// the bytes do not depend on it.
GeometryStats write_geometry(pack::PackBuilder& pack, std::vector<BatchGroup> groups,
                             const std::vector<std::string>& mesh_names, bool compress, unsigned jobs = 1,
                             float max_step = 0.001f);

}  // namespace meadow::cook
