// glTF 2.0 / GLB import through tinygltf. tinygltf parses; every accessor is then checked
// against its buffer here, since tinygltf trusts the file's offsets.
#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <map>

#include "meadow/cook/file_io.h"
#include "meadow/cook/source.h"

namespace fs = std::filesystem;

namespace meadow::cook {

namespace {

// Keeps images encoded: the cooker decodes them itself, and external ones by path.
bool keep_encoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  return true;
}

// File access for tinygltf (Debian's build leaves its callbacks unset).
bool fs_exists(const std::string& p, void*) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}
std::string fs_expand(const std::string& p, void*) { return p; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& p, void*) {
  std::string why;
  if (read_file(p, *out, why)) return true;
  if (err) {
    *err += "cannot read " + p + ": " + why;
    *err += '\n';
  }
  return false;
}
bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "meadow-cook does not write glTF\n";
  return false;
}

class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& m, const std::string& file, Diagnostics& d)
      : m_(m), file_(file), diags_(d) {}

  // Reads `components` floats per element (normalized integers are scaled to [0,1] / [-1,1]).
  bool floats(int index, int components, std::vector<float>& out, const char* what) {
    const uint8_t* base;
    size_t stride, count;
    int ctype, ncomp;
    bool normalized;
    if (!locate(index, base, stride, count, ctype, ncomp, normalized, what)) return false;
    if (ncomp != components) {
      diags_.error(file_, 0, std::string(what) + " accessor " + std::to_string(index) + " has " +
                                 std::to_string(ncomp) + " components, expected " +
                                 std::to_string(components));
      return false;
    }
    out.resize(count * components);
    for (size_t i = 0; i < count; ++i) {
      const uint8_t* e = base + i * stride;
      for (int c = 0; c < components; ++c) {
        float v = 0;
        switch (ctype) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&v, e + 4 * c, 4); break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = float(e[c]) / (normalized ? 255.f : 1.f); break;
          case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t x; std::memcpy(&x, e + c, 1);
            v = normalized ? std::max(float(x) / 127.f, -1.f) : float(x);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t x; std::memcpy(&x, e + 2 * c, 2);
            v = float(x) / (normalized ? 65535.f : 1.f);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t x; std::memcpy(&x, e + 2 * c, 2);
            v = normalized ? std::max(float(x) / 32767.f, -1.f) : float(x);
            break;
          }
          default:
            diags_.error(file_, 0, std::string(what) + " accessor has an unsupported component type");
            return false;
        }
        out[i * components + c] = v;
      }
    }
    return true;
  }

  bool indices(int index, std::vector<uint32_t>& out) {
    const uint8_t* base;
    size_t stride, count;
    int ctype, ncomp;
    bool normalized;
    if (!locate(index, base, stride, count, ctype, ncomp, normalized, "index")) return false;
    out.resize(count);
    for (size_t i = 0; i < count; ++i) {
      const uint8_t* e = base + i * stride;
      if (ctype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) out[i] = e[0];
      else if (ctype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        uint16_t x; std::memcpy(&x, e, 2); out[i] = x;
      } else if (ctype == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) std::memcpy(&out[i], e, 4);
      else {
        diags_.error(file_, 0, "index accessor " + std::to_string(index) + " is not unsigned");
        return false;
      }
    }
    return true;
  }

 private:
  bool locate(int index, const uint8_t*& base, size_t& stride, size_t& count, int& ctype,
              int& ncomp, bool& normalized, const char* what) {
    auto fail = [&](const std::string& msg) {
      diags_.error(file_, 0, std::string(what) + " accessor " + std::to_string(index) + ": " + msg);
      return false;
    };
    if (index < 0 || size_t(index) >= m_.accessors.size()) return fail("does not exist");
    const tinygltf::Accessor& a = m_.accessors[index];
    if (a.sparse.isSparse) return fail("sparse accessors are not supported");
    if (a.bufferView < 0 || size_t(a.bufferView) >= m_.bufferViews.size())
      return fail("has no buffer view");
    const tinygltf::BufferView& v = m_.bufferViews[a.bufferView];
    if (v.buffer < 0 || size_t(v.buffer) >= m_.buffers.size()) return fail("has no buffer");
    const tinygltf::Buffer& b = m_.buffers[v.buffer];
    ncomp = tinygltf::GetNumComponentsInType(a.type);
    int csize = tinygltf::GetComponentSizeInBytes(a.componentType);
    if (ncomp <= 0 || csize <= 0) return fail("has an unknown type");
    const size_t elem = size_t(ncomp) * size_t(csize);
    stride = v.byteStride ? v.byteStride : elem;
    count = a.count;
    if (v.byteOffset > b.data.size() || v.byteLength > b.data.size() - v.byteOffset)
      return fail("its buffer view lies outside buffer " + std::to_string(v.buffer));
    if (count > 0 && (a.byteOffset > v.byteLength ||
                      (count - 1) > (v.byteLength - a.byteOffset) / stride ||
                      a.byteOffset + (count - 1) * stride + elem > v.byteLength))
      return fail("runs past the end of its buffer view");
    base = b.data.data() + v.byteOffset + a.byteOffset;
    ctype = a.componentType;
    normalized = a.normalized;
    return true;
  }

  const tinygltf::Model& m_;
  const std::string& file_;
  Diagnostics& diags_;
};

glm::mat4 node_matrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(n.matrix[i]);
    return m;
  }
  glm::mat4 t(1.0f), r(1.0f), s(1.0f);
  if (n.translation.size() == 3)
    t[3] = glm::vec4(float(n.translation[0]), float(n.translation[1]), float(n.translation[2]), 1);
  if (n.rotation.size() == 4)
    r = glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]),
                                 float(n.rotation[2])));
  if (n.scale.size() == 3)
    s = glm::scale(glm::mat4(1.0f), glm::vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
  return t * r * s;
}

// Loads the file with tinygltf, images kept encoded, and reports why it cannot.
bool load_model(const fs::path& path, tinygltf::Model& model, Diagnostics& diags) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    diags.error(file, 0, fs::is_directory(path, ec) ? "is a folder, not a file" : "no such file");
    return false;
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_encoded, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{fs_exists, fs_expand, fs_read, fs_write, nullptr});
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
  std::string err, warn;
  const bool binary = path.extension() == ".glb" || path.extension() == ".GLB";
  bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, file)
                   : loader.LoadASCIIFromFile(&model, &err, &warn, file);
  if (!warn.empty()) diags.warn(file, 0, "tinygltf: " + warn);
  if (!ok) {
    diags.error(file, 0, "cannot read glTF: " + (err.empty() ? std::string("unknown error") : err));
    return false;
  }
  return true;
}

// False when the model requires an extension whose meaning the cooker would lose.
bool supported_extensions(const tinygltf::Model& model, const std::string& file, Diagnostics& diags) {
  for (const std::string& ext : model.extensionsRequired)
    if (ext != "KHR_materials_unlit" && ext != "KHR_texture_transform") {
      diags.error(file, 0, "requires extension " + ext + ", which meadow-cook does not support");
      return false;
    }
  return true;
}

// A triangle list from the indices of a list, strip or fan of triangles.
void triangulate(int mode, std::vector<uint32_t> idx, std::vector<uint32_t>& triangles) {
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    idx.resize(idx.size() / 3 * 3);
    triangles = std::move(idx);
    return;
  }
  for (size_t k = 2; k < idx.size(); ++k) {
    if (mode == TINYGLTF_MODE_TRIANGLE_FAN) triangles.insert(triangles.end(), {idx[0], idx[k - 1], idx[k]});
    else if (k % 2 == 0) triangles.insert(triangles.end(), {idx[k - 2], idx[k - 1], idx[k]});
    else triangles.insert(triangles.end(), {idx[k - 1], idx[k - 2], idx[k]});
  }
}

// What became of one primitive.
enum class Primitive { Mesh, Ignored, Failed };

// One loaded model turned into out's materials, meshes and nodes.
class ModelImport {
 public:
  ModelImport(const tinygltf::Model& model, const fs::path& path, SourceModel& out, Diagnostics& diags)
      : model_(model), path_(path), file_(path.string()), out_(out), diags_(diags) {}

  void materials() {
    for (const tinygltf::Material& gm : model_.materials) out_.materials.push_back(material(gm));
  }

  // Every triangle primitive becomes a mesh; false on a primitive the cooker cannot read.
  bool meshes() {
    const uint32_t default_material = uint32_t(out_.materials.size());
    bool used_default = false;
    AccessorReader reader(model_, file_, diags_);
    prims_of_.assign(model_.meshes.size(), {});
    for (size_t mi = 0; mi < model_.meshes.size(); ++mi)
      for (size_t pi = 0; pi < model_.meshes[mi].primitives.size(); ++pi) {
        const tinygltf::Primitive& p = model_.meshes[mi].primitives[pi];
        SourceMesh m;
        const Primitive result = primitive(reader, mi, pi, m);
        if (result == Primitive::Failed) return false;
        if (result == Primitive::Ignored) continue;
        if (p.material >= 0 && size_t(p.material) < default_material) {
          m.material = uint32_t(p.material);
        } else {
          m.material = default_material;
          used_default = true;
        }
        prims_of_[mi].push_back(uint32_t(out_.meshes.size()));
        out_.meshes.push_back(std::move(m));
      }
    if (used_default) {
      SourceMaterial m;
      m.name = "default";
      out_.materials.push_back(m);
    }
    return true;
  }

  // Walks the scene graph: every node that holds a mesh places each of its primitives.
  void place_nodes() {
    std::vector<int> roots;
    const int scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (size_t(scene) < model_.scenes.size()) roots = model_.scenes[scene].nodes;
    else
      for (size_t i = 0; i < model_.nodes.size(); ++i) roots.push_back(int(i));
    std::vector<std::pair<int, glm::mat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::mat4(1.0f)});
    std::vector<int> visits(model_.nodes.size(), 0);
    while (!stack.empty()) {
      auto [ni, parent] = stack.back();
      stack.pop_back();
      if (ni < 0 || size_t(ni) >= model_.nodes.size() || visits[ni]++ > 0) {
        if (ni >= 0 && size_t(ni) < model_.nodes.size())
          diags_.warn(file_, 0, "node " + std::to_string(ni) + " is reached twice; the node graph is not a tree");
        continue;
      }
      const tinygltf::Node& n = model_.nodes[ni];
      const glm::mat4 world = parent * node_matrix(n);
      if (n.mesh >= 0 && size_t(n.mesh) < prims_of_.size())
        for (uint32_t prim : prims_of_[n.mesh])
          out_.nodes.push_back({n.name, n.extras_json_string, prim, world});
      for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) stack.push_back({*c, world});
    }
  }

 private:
  SourceMaterial material(const tinygltf::Material& gm) {
    SourceMaterial m;
    m.name = gm.name;
    const auto& pbr = gm.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4)
      m.base_color = glm::vec4(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                               float(pbr.baseColorFactor[2]), float(pbr.baseColorFactor[3]));
    if (gm.emissiveFactor.size() == 3)
      m.emissive = glm::vec3(float(gm.emissiveFactor[0]), float(gm.emissiveFactor[1]),
                             float(gm.emissiveFactor[2]));
    // Blinn-Phong from metallic-roughness: rough surfaces get broad, weak highlights.
    const float rough = float(std::clamp(pbr.roughnessFactor, 0.05, 1.0));
    m.shininess = std::max(2.0f, 2.0f / (rough * rough * rough * rough) - 2.0f);
    m.specular = 0.04f + 0.5f * float(pbr.metallicFactor) * (1.0f - rough);
    if (gm.alphaMode == "MASK") m.alpha_mode = pack::AlphaMode::Cutout;
    else if (gm.alphaMode == "BLEND") m.alpha_mode = pack::AlphaMode::Blend;
    m.alpha_cutoff = float(gm.alphaCutoff);
    m.double_sided = gm.doubleSided;
    m.base_color_texture = texture_ref(pbr.baseColorTexture.index, "base colour");
    m.normal_texture = texture_ref(gm.normalTexture.index, "normal");
    return m;
  }

  TextureRef texture_ref(int texture_index, const char* role) {
    TextureRef ref;
    if (texture_index < 0) return ref;
    if (size_t(texture_index) >= model_.textures.size() || model_.textures[texture_index].source < 0 ||
        size_t(model_.textures[texture_index].source) >= model_.images.size()) {
      diags_.warn(file_, 0, std::string(role) + " texture " + std::to_string(texture_index) +
                                " does not exist; a checker fallback is used");
      ref.missing = true;
      ref.named_in = file_;
      return ref;
    }
    const tinygltf::Image& img = model_.images[model_.textures[texture_index].source];
    ref.named_in = file_;
    if (!img.uri.empty() && img.uri.rfind("data:", 0) != 0) {
      ref.path = (path_.parent_path() / img.uri).lexically_normal();
      std::error_code ec;
      if (!fs::is_regular_file(ref.path, ec)) {
        diags_.warn(file_, 0, "texture '" + img.uri + "' not found; a checker fallback is used");
        ref.missing = true;
      }
      out_.inputs.push_back(ref.path);  // missing too: the cache then notices when it appears
      ref.embedded = img.image;  // tinygltf already read it; saves a second read
    } else {
      ref.embedded = img.image;
      ref.embedded_name = img.name.empty() ? "image" + std::to_string(model_.textures[texture_index].source) : img.name;
      if (ref.embedded.empty()) ref.missing = true;
    }
    return ref;
  }

  // Primitive pi of mesh mi as m's name, attributes and triangles (its material aside).
  Primitive primitive(AccessorReader& reader, size_t mi, size_t pi, SourceMesh& m) {
    const tinygltf::Mesh& gm = model_.meshes[mi];
    const tinygltf::Primitive& p = gm.primitives[pi];
    const std::string where = "mesh '" + gm.name + "' primitive " + std::to_string(pi);
    if (p.extensions.count("KHR_draco_mesh_compression")) {
      diags_.error(file_, 0, where + " uses KHR_draco_mesh_compression, which meadow-cook does not decode");
      return Primitive::Failed;
    }
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      diags_.warn(file_, 0, where + " holds points or lines; ignored");
      return Primitive::Ignored;
    }
    auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) {
      diags_.warn(file_, 0, where + " has no positions; ignored");
      return Primitive::Ignored;
    }
    m.name = gm.name.empty() ? "mesh" + std::to_string(mi) : gm.name;
    if (!attributes(reader, p, pos->second, m)) return Primitive::Failed;
    std::vector<uint32_t> idx;
    if (!indices(reader, p, where, m.positions.size(), idx)) return Primitive::Failed;
    triangulate(mode, std::move(idx), m.indices);
    return m.indices.empty() ? Primitive::Ignored : Primitive::Mesh;
  }

  // Positions, and normals and texture coordinates where there is one per position.
  bool attributes(AccessorReader& reader, const tinygltf::Primitive& p, int positions, SourceMesh& m) {
    std::vector<float> f;
    if (!reader.floats(positions, 3, f, "POSITION")) return false;
    m.positions.resize(f.size() / 3);
    std::memcpy(m.positions.data(), f.data(), f.size() * 4);
    if (auto n = p.attributes.find("NORMAL"); n != p.attributes.end()) {
      if (!reader.floats(n->second, 3, f, "NORMAL")) return false;
      if (f.size() / 3 == m.positions.size()) {
        m.normals.resize(f.size() / 3);
        std::memcpy(m.normals.data(), f.data(), f.size() * 4);
      }
    }
    if (auto t = p.attributes.find("TEXCOORD_0"); t != p.attributes.end()) {
      if (!reader.floats(t->second, 2, f, "TEXCOORD_0")) return false;
      if (f.size() / 2 == m.positions.size()) {
        m.uvs.resize(f.size() / 2);
        std::memcpy(m.uvs.data(), f.data(), f.size() * 4);
      }
    }
    return true;
  }

  // The primitive's indices (0, 1, 2... when it has none), each checked against its vertices.
  bool indices(AccessorReader& reader, const tinygltf::Primitive& p, const std::string& where, size_t vertices,
               std::vector<uint32_t>& idx) {
    if (p.indices >= 0) {
      if (!reader.indices(p.indices, idx)) return false;
    } else {
      idx.resize(vertices);
      for (uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
    }
    for (uint32_t i : idx)
      if (i >= vertices) {
        diags_.error(file_, 0, where + " has index " + std::to_string(i) + " past its " +
                                   std::to_string(vertices) + " vertices");
        return false;
      }
    return true;
  }

  const tinygltf::Model& model_;
  const fs::path& path_;
  const std::string file_;
  SourceModel& out_;
  Diagnostics& diags_;
  // glTF mesh -> the SourceMesh indices of its primitives.
  std::vector<std::vector<uint32_t>> prims_of_;
};

}  // namespace

bool import_gltf(const fs::path& path, SourceModel& out, Diagnostics& diags) {
  tinygltf::Model model;
  if (!load_model(path, model, diags)) return false;
  out.path = path;
  out.inputs.push_back(path);
  for (const auto& b : model.buffers)
    if (!b.uri.empty() && b.uri.rfind("data:", 0) != 0) out.inputs.push_back(path.parent_path() / b.uri);
  if (!supported_extensions(model, path.string(), diags)) return false;

  ModelImport importer(model, path, out, diags);
  importer.materials();
  if (!importer.meshes()) return false;
  importer.place_nodes();
  if (out.meshes.empty()) {
    diags.error(path.string(), 0, "no triangles to cook");
    return false;
  }
  return true;
}

}  // namespace meadow::cook
