// The baseline for the load benchmark: what the original program did at start-up, as one
// process. It parses OBJ sources with assimp (triangulate, join identical vertices, smooth
// normals), decodes images with stb_image, uploads them with glTexImage2D and builds their
// mips with glGenerateMipmap, then draws one frame of every mesh into a framebuffer through a
// headless EGL context, and writes it as a PNG, as `meadow-view --headless --screenshot` does.
//
//   source_load [--size WxH] [--screenshot PNG] [--sky SKY_DIR] MODEL.obj... [TEXTURE.png...]
//
// Images named on the command line are loaded as 2D textures; a --sky folder's six day faces
// (day_px.png ...) and six night faces become two cubemaps. Materials sample the texture their
// MTL names, when it was loaded. Figures come from timing the whole process (scripts/bench.sh).
#include <glad/gl.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cstdio>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "platform.h"

namespace fs = std::filesystem;

namespace {

const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
uniform mat4 view_proj;
out vec3 v_normal;
out vec2 v_uv;
void main() {
  v_normal = normal;
  v_uv = uv;
  gl_Position = view_proj * vec4(position, 1.0);
})";

const char* kFragment = R"(#version 450 core
in vec3 v_normal;
in vec2 v_uv;
uniform sampler2D base;
out vec4 colour;
void main() {
  vec4 c = texture(base, v_uv);
  if (c.a < 0.5) discard;
  float light = 0.3 + 0.7 * max(dot(normalize(v_normal), normalize(vec3(0.4, 0.8, 0.3))), 0.0);
  colour = vec4(c.rgb * light, 1.0);
})";

GLuint compile(GLenum type, const char* text) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  return s;
}

struct Mesh {
  GLuint vao = 0;
  GLsizei count = 0;
  GLuint texture = 0;
};

GLuint upload_image(const fs::path& p, GLenum target, GLuint existing, GLenum face) {
  int w = 0, h = 0, c = 0;
  stbi_uc* px = stbi_load(p.c_str(), &w, &h, &c, 4);
  if (!px) {
    std::fprintf(stderr, "%s: cannot decode: %s\n", p.c_str(), stbi_failure_reason());
    return existing;
  }
  GLuint t = existing;
  if (!t) glGenTextures(1, &t);
  glBindTexture(target, t);
  glTexImage2D(face, 0, GL_SRGB8_ALPHA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, px);
  stbi_image_free(px);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  int width = 64, height = 36;
  fs::path screenshot, sky;
  std::vector<fs::path> models, images;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--size" && i + 1 < argc) std::sscanf(argv[++i], "%dx%d", &width, &height);
    else if (a == "--screenshot" && i + 1 < argc) screenshot = argv[++i];
    else if (a == "--sky" && i + 1 < argc) sky = argv[++i];
    else if (fs::path(a).extension() == ".obj") models.emplace_back(a);
    else images.emplace_back(a);
  }
  if (models.empty()) {
    std::fprintf(stderr, "usage: source_load [--size WxH] [--screenshot PNG] [--sky DIR] MODEL.obj... [IMAGE...]\n");
    return 2;
  }
  std::string error;
  auto platform = meadow::view::Platform::create({true, width, height, false, "source_load"}, error);
  if (!platform) {
    std::fprintf(stderr, "source_load: %s\n", error.c_str());
    return 1;
  }

  std::map<std::string, GLuint> textures;  // by file name
  for (const fs::path& p : images) {
    const GLuint t = upload_image(p, GL_TEXTURE_2D, 0, GL_TEXTURE_2D);
    if (!t) continue;
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    textures[p.filename().string()] = t;
  }
  if (!sky.empty()) {
    const char* faces[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    for (const char* which : {"day", "night"}) {
      GLuint cube = 0;
      for (int f = 0; f < 6; ++f)
        cube = upload_image(sky / (std::string(which) + "_" + faces[f] + ".png"), GL_TEXTURE_CUBE_MAP, cube,
                            GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f));
      if (cube) glGenerateMipmap(GL_TEXTURE_CUBE_MAP);
    }
  }
  GLuint white = 0;
  const uint32_t white_texel = 0xFFFFFFFFu;
  glGenTextures(1, &white);
  glBindTexture(GL_TEXTURE_2D, white);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, &white_texel);

  std::vector<Mesh> meshes;
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (const fs::path& path : models) {
    Assimp::Importer importer;
    const aiScene* scene =
        importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals);
    if (!scene) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), importer.GetErrorString());
      return 1;
    }
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      const aiMesh* am = scene->mMeshes[m];
      std::vector<float> v(size_t(am->mNumVertices) * 8);
      for (unsigned i = 0; i < am->mNumVertices; ++i) {
        float* o = &v[size_t(i) * 8];
        o[0] = am->mVertices[i].x, o[1] = am->mVertices[i].y, o[2] = am->mVertices[i].z;
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], o[c]), hi[c] = std::max(hi[c], o[c]);
        if (am->mNormals) o[3] = am->mNormals[i].x, o[4] = am->mNormals[i].y, o[5] = am->mNormals[i].z;
        if (am->mTextureCoords[0]) o[6] = am->mTextureCoords[0][i].x, o[7] = am->mTextureCoords[0][i].y;
      }
      std::vector<uint32_t> idx;
      idx.reserve(size_t(am->mNumFaces) * 3);
      for (unsigned f = 0; f < am->mNumFaces; ++f)
        if (am->mFaces[f].mNumIndices == 3) idx.insert(idx.end(), am->mFaces[f].mIndices, am->mFaces[f].mIndices + 3);
      Mesh mesh;
      GLuint buffers[2];
      glGenVertexArrays(1, &mesh.vao);
      glGenBuffers(2, buffers);
      glBindVertexArray(mesh.vao);
      glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(idx.size() * 4), idx.data(), GL_STATIC_DRAW);
      for (GLuint a = 0; a < 3; ++a) {
        glEnableVertexAttribArray(a);
        glVertexAttribPointer(a, a == 2 ? 2 : 3, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<void*>(uintptr_t(a * 12)));
      }
      mesh.count = GLsizei(idx.size());
      mesh.texture = white;
      aiString tex;
      if (scene->mMaterials[am->mMaterialIndex]->GetTexture(aiTextureType_DIFFUSE, 0, &tex) == AI_SUCCESS)
        if (auto it = textures.find(fs::path(tex.C_Str()).filename().string()); it != textures.end())
          mesh.texture = it->second;
      meshes.push_back(mesh);
    }
  }

  GLuint program = glCreateProgram();
  glAttachShader(program, compile(GL_VERTEX_SHADER, kVertex));
  glAttachShader(program, compile(GL_FRAGMENT_SHADER, kFragment));
  glLinkProgram(program);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) {
    std::fprintf(stderr, "source_load: the shader does not link\n");
    return 1;
  }
  GLuint fbo, colour, depth;
  glGenFramebuffers(1, &fbo);
  glGenRenderbuffers(1, &colour);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  glViewport(0, 0, width, height);
  glEnable(GL_DEPTH_TEST);
  glClearColor(0.6f, 0.7f, 0.9f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  // A camera that frames everything from above the front.
  const glm::vec3 centre = 0.5f * (glm::make_vec3(lo) + glm::make_vec3(hi));
  const float r = std::max(0.5f * glm::length(glm::make_vec3(hi) - glm::make_vec3(lo)), 1e-3f);
  const glm::mat4 view = glm::lookAt(centre + r * glm::vec3(0.0f, 1.2f, 2.0f), centre, glm::vec3(0, 1, 0));
  const glm::mat4 view_proj = glm::perspective(glm::radians(60.0f), float(width) / float(height), 0.01f * r, 10.0f * r) * view;
  const float* vp = glm::value_ptr(view_proj);
  glUseProgram(program);
  glUniformMatrix4fv(glGetUniformLocation(program, "view_proj"), 1, GL_FALSE, vp);
  glUniform1i(glGetUniformLocation(program, "base"), 0);
  for (const Mesh& m : meshes) {
    glBindTexture(GL_TEXTURE_2D, m.texture);
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }
  std::vector<uint8_t> pixels(size_t(width) * height * 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  if (!screenshot.empty() && !stbi_write_png(screenshot.c_str(), width, height, 4, pixels.data(), width * 4)) {
    std::fprintf(stderr, "%s: cannot write\n", screenshot.c_str());
    return 1;
  }
  return glGetError() == GL_NO_ERROR ? 0 : 1;
}
