// Source geometry and materials as the importers hand them to the cooker: plain data in the
// viewer's space (Y up, metres), independent of the file format it came from.
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <span>
#include <string>
#include <vector>

#include "meadow/cook/diagnostics.h"
#include "meadow/pack/format.h"

namespace meadow::cook {

// A texture a material uses, resolved to a file, with where the source named it.
struct TextureRef {
  std::filesystem::path path;  // empty: none
  std::string named_in;        // the file that named it (MTL, glTF) for messages
  int line = 0;
  bool missing = false;  // named but not found: the cooker binds a visible fallback
  std::vector<uint8_t> embedded;  // encoded image bytes held inside the model (GLB)
  std::string embedded_name;
  explicit operator bool() const { return !path.empty() || missing || !embedded.empty(); }
};

struct SourceMaterial {
  std::string name;
  glm::vec4 base_color{1.0f};  // linear
  glm::vec3 emissive{0.0f};
  float specular = 0.1f;
  float shininess = 32.0f;
  pack::AlphaMode alpha_mode = pack::AlphaMode::Opaque;
  float alpha_cutoff = 0.5f;
  bool double_sided = false;
  bool double_sided_inferred = false;  // set by double_side_open_surfaces, for the report
  TextureRef base_color_texture;
  TextureRef alpha_texture;  // OBJ map_d: a separate coverage mask
  TextureRef normal_texture;
};

// Indexed triangles. Importers may emit one vertex per corner: the cooker welds.
struct SourceMesh {
  std::string name;
  uint32_t material = 0;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty: the cooker computes smooth normals
  std::vector<glm::vec2> uvs;      // empty: zero
  std::vector<uint32_t> indices;
};

// A placement of a mesh (glTF nodes; OBJ objects are placed once at identity).
struct SourceNode {
  std::string name;
  std::string extras;  // glTF node extras, as JSON text; empty when none
  uint32_t mesh = 0;
  glm::mat4 transform{1.0f};
};

struct SourceModel {
  std::filesystem::path path;
  std::vector<SourceMaterial> materials;
  std::vector<SourceMesh> meshes;
  std::vector<SourceNode> nodes;
  // Every file the model was read from (the model, MTL libraries, buffers, textures that
  // exist): the inputs of an incremental cook.
  std::vector<std::filesystem::path> inputs;
};

// Whether a mesh is an open surface, one whose back can be seen: some edge (between positions,
// whatever the corners' normals and UVs) belongs to one triangle only. A roof sheet is; a box
// is not.
bool is_open_surface(const SourceMesh& mesh);

// The same for an object made of parts (OBJ splits an object by material): per part, whether a
// triangle of it has an edge that no other triangle of the whole object shares.
std::vector<bool> open_parts(std::span<const SourceMesh* const> parts);

// OBJ says nothing of sidedness, and Blender draws both sides of every face: a material that an
// open surface uses (an object's open parts, its nodes' meshes taken together) is drawn
// double-sided (a roof's overhang seen from below, a barn's inside), as Blender shows it; one
// only closed meshes use keeps back-face culling, which no view from outside can tell apart.
// (glTF says so per material, and is taken at its word.)
void double_side_open_surfaces(SourceModel& model);

// Reads an OBJ (with its MTL libraries) through assimp, or a glTF 2.0 / GLB through tinygltf,
// chosen by extension. Problems go to `diags` with file and line; returns false when the model
// cannot be used (an error was reported).
bool import_model(const std::filesystem::path& path, SourceModel& out, Diagnostics& diags);
bool import_obj(const std::filesystem::path& path, SourceModel& out, Diagnostics& diags);
bool import_gltf(const std::filesystem::path& path, SourceModel& out, Diagnostics& diags);

}  // namespace meadow::cook
