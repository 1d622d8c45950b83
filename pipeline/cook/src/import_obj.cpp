// OBJ/MTL import. Geometry goes through assimp. Before that, a fast line scan of the OBJ checks
// every face index (assimp reports a bad index without a line number, or not at all) and finds
// the MTL libraries; the MTL files are read here, since their format is a few keywords and
// assimp loses the line numbers, texture options and paths with spaces that artists need.
#include <algorithm>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

#include "meadow/cook/source.h"
#include "obj_module.h"

namespace fs = std::filesystem;

namespace meadow::cook {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::pair<std::string_view, std::string_view> split_keyword(std::string_view line) {
  line = trim(line);
  size_t sp = line.find_first_of(" \t");
  if (sp == std::string_view::npos) return {line, {}};
  return {line.substr(0, sp), trim(line.substr(sp))};
}

std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

bool parse_float(std::string_view t, float& v) {
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && p == t.data() + t.size();
}

// A path as an artist's exporter wrote it: backslashes, spaces, absolute paths from another
// machine. Resolved against `dir`; an absolute path that does not exist falls back to its file
// name beside the MTL, which is where exporters that copy textures put them.
fs::path resolve_path(std::string_view raw, const fs::path& dir, bool& found) {
  std::string p(raw);
  for (char& c : p)
    if (c == '\\') c = '/';
  fs::path candidate = fs::path(p).is_absolute() ? fs::path(p) : dir / p;
  std::error_code ec;
  if (fs::is_regular_file(candidate, ec)) {
    found = true;
    return candidate.lexically_normal();
  }
  fs::path beside = dir / fs::path(p).filename();
  if (fs::is_regular_file(beside, ec)) {
    found = true;
    return beside.lexically_normal();
  }
  found = false;
  return candidate.lexically_normal();
}

// Number of arguments each MTL texture option takes (the rest of the line is the file).
int option_args(std::string_view opt) {
  if (opt == "-blendu" || opt == "-blendv" || opt == "-cc" || opt == "-clamp" ||
      opt == "-imfchan" || opt == "-texres" || opt == "-type" || opt == "-bm" || opt == "-boost")
    return 1;
  if (opt == "-mm") return 2;
  if (opt == "-o" || opt == "-s" || opt == "-t") return 3;  // trailing args are optional
  return 0;
}

std::string_view texture_file(std::string_view rest) {
  // Skip "-opt args..." groups; numeric args of -o/-s/-t may be fewer than three.
  while (true) {
    rest = trim(rest);
    if (rest.size() < 2 || rest[0] != '-') return rest;
    size_t sp = rest.find_first_of(" \t");
    if (sp == std::string_view::npos) return {};
    std::string_view opt = rest.substr(0, sp);
    rest = trim(rest.substr(sp));
    int n = option_args(opt);
    for (int k = 0; k < n && !rest.empty(); ++k) {
      size_t e = rest.find_first_of(" \t");
      std::string_view arg = rest.substr(0, e);
      float dummy;
      bool numeric = parse_float(arg, dummy);
      if (!numeric && (opt == "-o" || opt == "-s" || opt == "-t") && k > 0) break;
      rest = e == std::string_view::npos ? std::string_view{} : trim(rest.substr(e));
    }
  }
}

void read_mtl(const fs::path& mtl, std::map<std::string, SourceMaterial>& out,
              std::vector<fs::path>& inputs, Diagnostics& diags) {
  std::ifstream in(mtl, std::ios::binary);
  const std::string file = mtl.string();
  const fs::path dir = mtl.parent_path();
  SourceMaterial* cur = nullptr;
  std::string line;
  int lineno = 0;
  auto floats = [&](std::string_view args, float* v, int n, std::string_view key) {
    auto t = tokens(args);
    if (int(t.size()) < n) {
      diags.warn(file, lineno, std::string(key) + " needs " + std::to_string(n) + " numbers");
      return false;
    }
    for (int i = 0; i < n; ++i)
      if (!parse_float(t[i], v[i])) {
        diags.warn(file, lineno, std::string(key) + ": '" + std::string(t[i]) + "' is not a number");
        return false;
      }
    return true;
  };
  while (std::getline(in, line)) {
    ++lineno;
    auto [key, rest] = split_keyword(line);
    if (key.empty() || key[0] == '#') continue;
    if (key == "newmtl") {
      std::string name(rest);
      cur = &out[name];
      *cur = SourceMaterial{};
      cur->name = name;
      cur->base_color = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
      continue;
    }
    if (!cur) continue;
    float v[3];
    if (key == "Kd") {
      if (floats(rest, v, 3, key)) cur->base_color = glm::vec4(v[0], v[1], v[2], cur->base_color.a);
    } else if (key == "Ke") {
      if (floats(rest, v, 3, key)) cur->emissive = glm::vec3(v[0], v[1], v[2]);
    } else if (key == "Ks") {
      if (floats(rest, v, 3, key)) cur->specular = (v[0] + v[1] + v[2]) / 3.0f;
    } else if (key == "Ns") {
      if (floats(rest, v, 1, key)) cur->shininess = std::max(1.0f, v[0]);
    } else if (key == "d" || key == "Tr") {
      if (floats(rest, v, 1, key)) {
        float alpha = key == "d" ? v[0] : 1.0f - v[0];
        cur->base_color.a = std::clamp(alpha, 0.0f, 1.0f);
        if (cur->base_color.a < 0.999f && cur->alpha_mode == pack::AlphaMode::Opaque)
          cur->alpha_mode = pack::AlphaMode::Blend;
      }
    } else if (key == "map_Kd" || key == "map_d" || key == "map_Bump" || key == "map_bump" ||
               key == "bump" || key == "norm") {
      std::string_view name = texture_file(rest);
      if (name.empty()) {
        diags.warn(file, lineno, std::string(key) + " names no file");
        continue;
      }
      bool found = false;
      TextureRef ref;
      ref.path = resolve_path(name, dir, found);
      ref.named_in = file;
      ref.line = lineno;
      if (!found) {
        diags.warn(file, lineno,
                   "texture '" + std::string(name) + "' not found; material '" + cur->name +
                       "' gets a checker fallback");
        ref.missing = true;
      }
      inputs.push_back(ref.path);  // missing too: the cache then notices when it appears
      if (key == "map_Kd") cur->base_color_texture = ref;
      else if (key == "map_d") {
        cur->alpha_texture = ref;
        cur->alpha_mode = pack::AlphaMode::Cutout;  // an alpha mask on foliage means cutout
      } else cur->normal_texture = ref;
    }
  }
}

struct ObjScan {
  std::vector<fs::path> mtl_files;
};

// Checks every face index against the vertices defined before it and that every vertex and
// face line is whole (assimp reads a face of two corners as a line and drops it, and refuses a
// short vertex line without saying where), and finds mtllib lines.
class ObjScanner {
 public:
  ObjScanner(const fs::path& path, ObjScan& scan, std::vector<fs::path>& inputs, Diagnostics& diags)
      : path_(path), file_(path.string()), scan_(scan), inputs_(inputs), diags_(diags),
        errors_(int(diags.items().size())) {}

  bool run() {
    std::ifstream in(path_, std::ios::binary);
    std::string line;
    while (std::getline(in, line)) {
      ++lineno_;
      ended_ = !in.eof();
      if (!is_text(line)) return false;
      auto [key, rest] = split_keyword(line);
      if (key == "v" || key == "vt" || key == "vn") {
        if (!vertex(key, rest)) return false;
      } else if (key == "f" || key == "l" || key == "p") {
        if (!primitive(key, rest)) return false;
      } else if (key == "mtllib") {
        mtllib(rest);
      }
    }
    return finish(in);
  }

 private:
  // False, with the reason, for what cannot be OBJ text at all.
  bool is_text(const std::string& line) {
    if (const std::string_view bom = std::string_view(line).substr(0, 2);
        lineno_ == 1 && (bom == "\xFE\xFF" || bom == "\xFF\xFE")) {  // a UTF-16 byte order mark
      diags_.error(file_, 0, "the file is UTF-16 text; save it as UTF-8");
      return false;
    }
    if (line.find('\0') != std::string::npos) {
      // assimp reads such a line only up to the NUL (and leaks the mesh it then refuses).
      diags_.error(file_, lineno_, "a NUL byte in a text file: the file is binary or damaged");
      return false;
    }
    return true;
  }

  // A v, vt or vn line. False when there are too many bad lines to go on.
  bool vertex(std::string_view key, std::string_view rest) {
    const int slot = key == "v" ? 0 : key == "vt" ? 1 : 2;
    static const char* kWhat[3] = {"a vertex (v)", "a texture coordinate (vt)", "a normal (vn)"};
    const auto numbers = tokens(rest);
    const size_t has = numbers.size();
    if (has < (slot == 1 ? 2u : 3u) && !malformed(kWhat[slot], slot == 1 ? "2 numbers" : "3 numbers", has))
      return false;
    // assimp skips what it cannot read as a number, so the vertices after it are numbered
    // differently from the file and faces point at the wrong ones (or past the end).
    for (size_t i = 0; i < std::min<size_t>(has, slot == 1 ? 2 : 3); ++i) {
      std::string_view t = numbers[i];
      if (!t.empty() && t[0] == '+') t.remove_prefix(1);
      float value = 0;
      // Only the start must be a number: assimp, and the files it reads ("3.1+e2"), ignore
      // what follows one.
      const auto [end, err] = std::from_chars(t.data(), t.data() + t.size(), value);
      if (err == std::errc::invalid_argument || end == t.data()) {
        diags_.error(file_, lineno_, std::string(kWhat[slot]) + " has '" + std::string(numbers[i]) + "' where a number should be");
        ok_ = false;
        if (++bad_lines_ >= 20) return false;
      }
    }
    ++counts_[slot];
    return true;
  }

  // An f, l or p line. False when there are too many bad lines or indices to go on.
  bool primitive(std::string_view key, std::string_view rest) {
    ++primitives_;
    if (const size_t has = tokens(rest).size(); key == "f" && has < 3 && !malformed("a face", "at least 3 corners", has))
      return false;
    for (std::string_view corner : tokens(rest)) {
      for (int slot = 0; slot < 3 && !corner.empty(); ++slot) {
        size_t slash = corner.find('/');
        std::string_view num = corner.substr(0, slash);
        corner = slash == std::string_view::npos ? std::string_view{} : corner.substr(slash + 1);
        if (num.empty()) continue;  // "1//3"
        if (!corner_index(slot, num)) return false;
      }
    }
    return true;
  }

  // One index of a face corner (slot 0 vertex, 1 texture coordinate, 2 normal). False when
  // there are too many bad indices to go on.
  bool corner_index(int slot, std::string_view num) {
    int64_t idx = 0;
    auto [p, ec] = std::from_chars(num.data(), num.data() + num.size(), idx);
    static const char* kWhat[3] = {"vertex", "texture coordinate", "normal"};
    if (ec != std::errc() || p != num.data() + num.size()) {
      std::string msg(1, '\'');
      msg += num;
      msg += "' is not a ";
      msg += kWhat[slot];
      diags_.error(file_, lineno_, msg + " index");
      ok_ = false;
    } else {
      int64_t resolved = idx < 0 ? counts_[slot] + idx + 1 : idx;
      if (idx == 0 || resolved < 1 || resolved > counts_[slot]) {
        diags_.error(file_, lineno_,
                     "face refers to " + std::string(kWhat[slot]) + " " + std::to_string(idx) + ", but " +
                         std::to_string(counts_[slot]) + " are defined so far");
        ok_ = false;
      }
    }
    if (!ok_ && int(diags_.items().size()) > errors_) {
      errors_ = int(diags_.items().size());
      if (++bad_indices_ >= 20) {
        diags_.error(file_, lineno_, "too many bad face indices; giving up");
        return false;
      }
    }
    return true;
  }

  // One name with spaces, or several names separated by spaces.
  void mtllib(std::string_view rest) {
    bool found = false;
    fs::path whole = resolve_path(rest, path_.parent_path(), found);
    if (found) {
      scan_.mtl_files.push_back(whole);
      return;
    }
    for (std::string_view name : tokens(rest)) {
      fs::path p = resolve_path(name, path_.parent_path(), found);
      if (found) {
        scan_.mtl_files.push_back(p);
      } else {
        diags_.warn(file_, lineno_,
                    "material library '" + std::string(name) + "' not found; its materials become flat grey");
        inputs_.push_back(p);  // an input all the same: the cache notices when it appears
      }
    }
  }

  // False when there are too many to go on. A bad last line with no newline after it is most
  // likely a file cut short, and is called that.
  bool malformed(const char* what, const char* need, size_t has) {
    diags_.error(file_, lineno_,
                 std::string(what) + " needs " + need + ", this one has " + std::to_string(has) +
                     (ended_ ? "" : " (the file ends in the middle of this line: is it cut short?)"));
    ok_ = false;
    errors_ = int(diags_.items().size());
    if (++bad_lines_ < 20) return true;
    diags_.error(file_, lineno_, "too many malformed lines; giving up");
    return false;
  }

  // After the last line: a file with nothing to cook fails, the rest gives its MTL files as inputs.
  bool finish(const std::ifstream& in) {
    if (lineno_ == 0 && !in.eof()) {
      diags_.error(file_, 0, "cannot read file");
      return false;
    }
    if (lineno_ == 0) {
      diags_.error(file_, 0, "the file is empty");
      return false;
    }
    if (ok_ && primitives_ == 0) {
      diags_.error(file_, 0, std::string("no faces (f lines), so nothing to cook") +
                                 (ended_ ? "" : " (the file ends in the middle of a line: is it cut short?)"));
      return false;
    }
    inputs_.insert(inputs_.end(), scan_.mtl_files.begin(), scan_.mtl_files.end());
    return ok_;
  }

  const fs::path& path_;
  const std::string file_;
  ObjScan& scan_;
  std::vector<fs::path>& inputs_;
  Diagnostics& diags_;
  int64_t counts_[3] = {0, 0, 0};  // v, vt, vn
  int lineno_ = 0;
  bool ok_ = true;
  // Diagnostics when a bad index or malformed line was last counted.
  int errors_;
  int bad_indices_ = 0, bad_lines_ = 0, primitives_ = 0;
  bool ended_ = true;  // the last line read ended with a newline
};

bool scan_obj(const fs::path& path, ObjScan& scan, std::vector<fs::path>& inputs, Diagnostics& diags) {
  return ObjScanner(path, scan, inputs, diags).run();
}

// Materials that meshes use, matched by name to the MTL entries read before. (assimp adds a
// default material to every OBJ, used or not.)
class MaterialMatcher {
 public:
  MaterialMatcher(const aiScene& scene, const std::map<std::string, SourceMaterial>& library,
                  std::vector<SourceMaterial>& materials)
      : scene_(scene), library_(library), materials_(materials), material_of_(scene.mNumMaterials, -1) {}

  // The index in `materials` of assimp's material i, added there on first use.
  uint32_t operator()(unsigned i) {
    if (i >= scene_.mNumMaterials) i = 0;
    if (material_of_[i] >= 0) return uint32_t(material_of_[i]);
    aiString name;
    scene_.mMaterials[i]->Get(AI_MATKEY_NAME, name);
    std::string n = name.C_Str();
    if (auto it = by_name_.find(n); it != by_name_.end()) return uint32_t(material_of_[i] = int(it->second));
    SourceMaterial m;
    if (auto it = library_.find(n); it != library_.end()) {
      m = it->second;
    } else {
      m.name = n.empty() || n == AI_DEFAULT_MATERIAL_NAME ? "default" : n;
      m.base_color = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    }
    by_name_[n] = uint32_t(materials_.size());
    material_of_[i] = int(materials_.size());
    materials_.push_back(m);
    return uint32_t(material_of_[i]);
  }

 private:
  const aiScene& scene_;
  const std::map<std::string, SourceMaterial>& library_;
  std::vector<SourceMaterial>& materials_;
  std::vector<int> material_of_;
  std::map<std::string, uint32_t> by_name_;
};

SourceMesh convert_mesh(const aiMesh& am, uint32_t material) {
  SourceMesh m;
  m.name = am.mName.C_Str();
  m.material = material;
  m.positions.resize(am.mNumVertices);
  for (unsigned v = 0; v < am.mNumVertices; ++v)
    m.positions[v] = {am.mVertices[v].x, am.mVertices[v].y, am.mVertices[v].z};
  if (am.HasNormals()) {
    m.normals.resize(am.mNumVertices);
    for (unsigned v = 0; v < am.mNumVertices; ++v) m.normals[v] = {am.mNormals[v].x, am.mNormals[v].y, am.mNormals[v].z};
  }
  if (am.HasTextureCoords(0)) {
    m.uvs.resize(am.mNumVertices);
    // OBJ puts v = 0 at the bottom of the image; packs put it at the first stored row.
    for (unsigned v = 0; v < am.mNumVertices; ++v)
      m.uvs[v] = {am.mTextureCoords[0][v].x, 1.0f - am.mTextureCoords[0][v].y};
  }
  m.indices.reserve(size_t(am.mNumFaces) * 3);
  for (unsigned f = 0; f < am.mNumFaces; ++f) {
    const aiFace& face = am.mFaces[f];
    if (face.mNumIndices != 3) continue;
    m.indices.insert(m.indices.end(), {face.mIndices[0], face.mIndices[1], face.mIndices[2]});
  }
  return m;
}

// Every assimp mesh with triangles becomes one of out's meshes. Returns, for each assimp mesh,
// its index in out.meshes (-1: it had none), and warns of the rest.
std::vector<int> convert_meshes(const aiScene& scene, const std::map<std::string, SourceMaterial>& library,
                                SourceModel& out, Diagnostics& diags) {
  MaterialMatcher material_for(scene, library, out.materials);
  size_t skipped = 0;
  std::vector<int> mesh_index(scene.mNumMeshes, -1);
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh* am = scene.mMeshes[i];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || am->mNumFaces == 0) {
      ++skipped;
      continue;
    }
    const uint32_t material = material_for(am->mMaterialIndex);
    mesh_index[i] = int(out.meshes.size());
    out.meshes.push_back(convert_mesh(*am, material));
  }
  if (out.materials.empty()) {
    SourceMaterial m;
    m.name = "default";
    m.base_color = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    out.materials.push_back(m);
  }
  if (skipped)
    diags.warn(out.path.string(), 0, std::to_string(skipped) + " point or line groups ignored (no triangles)");
  return mesh_index;
}

// OBJ has no hierarchy worth keeping, but assimp's node transforms are honoured.
void place_nodes(const aiScene& scene, const std::vector<int>& mesh_index, SourceModel& out) {
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack = {{scene.mRootNode, aiMatrix4x4()}};
  while (!stack.empty()) {
    auto [node, parent] = stack.back();
    stack.pop_back();
    aiMatrix4x4 world = parent * node->mTransformation;
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      int mi = mesh_index[node->mMeshes[k]];
      if (mi < 0) continue;
      SourceNode n;
      n.name = node->mName.C_Str();
      n.mesh = uint32_t(mi);
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) n.transform[c][r] = world[r][c];
      out.nodes.push_back(n);
    }
    for (int c = int(node->mNumChildren) - 1; c >= 0; --c) stack.push_back({node->mChildren[c], world});
  }
}

}  // namespace

bool import_obj_with_assimp(const fs::path& path, SourceModel& out, Diagnostics& diags) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    diags.error(file, 0, fs::is_directory(path, ec) ? "is a folder, not a file" : "no such file");
    return false;
  }
  out.path = path;
  out.inputs.push_back(path);
  ObjScan scan;
  if (!scan_obj(path, scan, out.inputs, diags)) return false;

  std::map<std::string, SourceMaterial> library;
  for (const fs::path& mtl : scan.mtl_files) read_mtl(mtl, library, out.inputs, diags);

  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      file, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_FindInvalidData);
  if (!scene || !scene->mRootNode) {
    diags.error(file, 0, std::string("assimp cannot read it: ") + importer.GetErrorString());
    return false;
  }
  place_nodes(*scene, convert_meshes(*scene, library, out, diags), out);
  if (out.meshes.empty()) {
    diags.error(file, 0, "no triangles to cook");
    return false;
  }
  return true;
}

}  // namespace meadow::cook

// The module's entry points (see obj_module.h): looked up by name with dlsym.
extern "C" {
const char* meadow_obj_module_build() { return meadow::cook::obj_module_build(); }
bool meadow_obj_import(const std::filesystem::path* path, meadow::cook::SourceModel* out,
                       meadow::cook::Diagnostics* diags) {
  return meadow::cook::import_obj_with_assimp(*path, *out, *diags);
}
}
