// The alpha masks the depth passes sample (runtime/alpha_mask.h) against llvmpipe's own
// decoding of the BC3 blocks, read through a shader as the passes read them: texel for texel at
// every mip, through the samplers the passes bind, and filtered bilinearly. Headless EGL, as the
// viewer runs; the rounding is llvmpipe's, so another renderer skips the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <string>
#include <vector>

#include "bc3_blocks.h"
#include "gl.h"
#include "platform.h"
#include "runtime/alpha_mask.h"

using namespace meadow::view;
using meadow::pack::TextureFormat;
using meadow::test::bc3_block;

namespace {

GLuint compile(GLenum kind, const char* src) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  EXPECT_TRUE(ok);
  return s;
}

// Draws a w x h target whose every pixel is the alpha of `tex` sampled at level `level` through
// `sampler`, at the texel's centre moved by `offset` texels; returns the pixels' alpha.
class AlphaReader {
 public:
  AlphaReader() {
    const char* vs = "#version 450 core\nvoid main() { vec2 p = vec2((gl_VertexID & 1) * 4 - 1, (gl_VertexID & 2) * 2 - 1); "
                     "gl_Position = vec4(p, 0, 1); }\n";
    const char* fs = "#version 450 core\nlayout(binding = 0) uniform sampler2D t;\nlayout(location = 0) uniform float level;\n"
                     "layout(location = 1) uniform vec2 offset;\nout vec4 o;\n"
                     "void main() { vec2 size = vec2(textureSize(t, int(level)));\n"
                     "  o = vec4(textureLod(t, (floor(gl_FragCoord.xy) + 0.5 + offset) / size, level).a); }\n";
    program_ = glCreateProgram();
    glAttachShader(program_, compile(GL_VERTEX_SHADER, vs));
    glAttachShader(program_, compile(GL_FRAGMENT_SHADER, fs));
    glLinkProgram(program_);
    vao_ = gl::make_vertex_array();
  }
  ~AlphaReader() { glDeleteProgram(program_); }
  std::vector<uint8_t> read(GLuint tex, GLuint sampler, int level, int w, int h, float dx = 0, float dy = 0) {
    gl::Texture target = gl::make_texture(GL_TEXTURE_2D);
    glTextureStorage2D(target.id(), 1, GL_RGBA8, w, h);
    gl::Framebuffer fbo = gl::make_framebuffer();
    glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, target.id(), 0);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    glViewport(0, 0, w, h);
    glUseProgram(program_);
    glUniform1f(0, float(level));
    glUniform2f(1, dx, dy);
    glBindTextureUnit(0, tex);
    glBindSampler(0, sampler);
    glBindVertexArray(vao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    std::vector<uint8_t> rgba(size_t(w * h * 4));
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    std::vector<uint8_t> a(size_t(w * h));
    for (size_t i = 0; i < a.size(); ++i) a[i] = rgba[4 * i];
    return a;
  }

 private:
  GLuint program_ = 0;
  gl::VertexArray vao_;
};

int differing(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  int n = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) n += a[i] != b[i];
  return n + int(std::max(a.size(), b.size()) - std::min(a.size(), b.size()));
}

// The headless context, made once and kept to the process's end: tearing it down unloads
// Mesa's driver, whose last allocations LeakSanitizer (the asan preset) then reports as leaks.
Platform* gl_context(std::string& error) {
  static Platform* platform = Platform::create({.headless = true, .width = 64, .height = 64}, error).release();
  return platform;
}

}  // namespace

TEST(AlphaMaskGL, IsLlvmpipesOwnDecodingAtEveryMipThroughThePassesSamplers) {
  std::string error;
  ASSERT_TRUE(gl_context(error)) << error;
  const std::string renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  if (renderer.find("llvmpipe") == std::string::npos) GTEST_SKIP() << "the rounding is llvmpipe's; this is " << renderer;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  AlphaReader reader;
  // The samplers the depth passes bind: the casters' (nearest texel of the nearest mip), the
  // prepass's (trilinear); and bilinear within one mip.
  gl::Sampler nearest = gl::make_sampler(GL_NEAREST_MIPMAP_NEAREST, GL_NEAREST, GL_REPEAT);
  gl::Sampler bilinear = gl::make_sampler(GL_LINEAR_MIPMAP_NEAREST, GL_LINEAR, GL_REPEAT);

  // Every pair of endpoints with every index (block (x, y): endpoints x and y, texel t index
  // t mod 8), one mip of 1024 x 1024.
  {
    std::vector<uint8_t> blocks(256 * 256 * 16);
    std::array<int, 16> index{};
    for (int t = 0; t < 16; ++t) index[size_t(t)] = t % 8;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) {
        const std::vector<uint8_t> b = bc3_block(uint8_t(x), uint8_t(y), index);
        std::copy(b.begin(), b.end(), blocks.begin() + (y * 256 + x) * 16);
      }
    gl::Texture bc3 = gl::make_texture(GL_TEXTURE_2D);
    glTextureStorage2D(bc3.id(), 1, GL_COMPRESSED_RGBA_S3TC_DXT5_EXT, 1024, 1024);
    glCompressedTextureSubImage2D(bc3.id(), 0, 0, 0, 1024, 1024, GL_COMPRESSED_RGBA_S3TC_DXT5_EXT, GLsizei(blocks.size()),
                                  blocks.data());
    EXPECT_EQ(differing(reader.read(bc3.id(), nearest.id(), 0, 1024, 1024), alpha_mask_of(TextureFormat::BC3, blocks, 1024, 1024)), 0)
        << "texels whose alpha llvmpipe decodes otherwise";
  }

  // Random blocks (any 16 bytes are a BC3 block) in a 36 x 20 texture's whole mip chain, down to
  // 1 x 1 (its blocks cut at the mips' edges), as GpuPacks makes a mask: R8, alpha from red.
  const int w = 36, h = 20, mips = 6;
  std::mt19937 rng(1234);
  gl::Texture bc3 = gl::make_texture(GL_TEXTURE_2D);
  glTextureStorage2D(bc3.id(), mips, GL_COMPRESSED_RGBA_S3TC_DXT5_EXT, w, h);
  gl::Texture mask = gl::make_texture(GL_TEXTURE_2D);
  glTextureStorage2D(mask.id(), mips, GL_R8, w, h);
  glTextureParameteri(mask.id(), GL_TEXTURE_SWIZZLE_A, GL_RED);
  for (int level = 0; level < mips; ++level) {
    const int lw = std::max(w >> level, 1), lh = std::max(h >> level, 1);
    std::vector<uint8_t> blocks(size_t((lw + 3) / 4 * ((lh + 3) / 4) * 16));
    for (uint8_t& b : blocks) b = uint8_t(rng());
    if (level == 0) blocks[0] = 200, blocks[1] = 10, blocks[16] = 10, blocks[17] = 200;  // both palettes
    glCompressedTextureSubImage2D(bc3.id(), level, 0, 0, lw, lh, GL_COMPRESSED_RGBA_S3TC_DXT5_EXT, GLsizei(blocks.size()),
                                  blocks.data());
    const std::vector<uint8_t> alpha = alpha_mask_of(TextureFormat::BC3, blocks, uint32_t(lw), uint32_t(lh));
    ASSERT_EQ(alpha.size(), size_t(lw * lh));
    glTextureSubImage2D(mask.id(), level, 0, 0, lw, lh, GL_RED, GL_UNSIGNED_BYTE, alpha.data());
  }
  for (int level = 0; level < mips; ++level) {
    const int lw = std::max(w >> level, 1), lh = std::max(h >> level, 1);
    EXPECT_EQ(differing(reader.read(mask.id(), nearest.id(), level, lw, lh), reader.read(bc3.id(), nearest.id(), level, lw, lh)), 0)
        << "mip " << level << " (" << lw << "x" << lh << "), each texel";
    EXPECT_EQ(differing(reader.read(mask.id(), bilinear.id(), level, lw, lh, 0.37f, 0.11f),
                        reader.read(bc3.id(), bilinear.id(), level, lw, lh, 0.37f, 0.11f)),
              0)
        << "mip " << level << ", bilinear between texels";
  }
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}
