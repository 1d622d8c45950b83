#include "runtime/sky_light.h"

#include "meadow/pack/texels.h"

#include <cmath>

namespace meadow::view {

namespace {
std::array<float, 9> basis(glm::vec3 d) {
  return {0.282095f,
          0.488603f * d.y,
          0.488603f * d.z,
          0.488603f * d.x,
          1.092548f * d.x * d.y,
          1.092548f * d.y * d.z,
          0.315392f * (3.0f * d.z * d.z - 1.0f),
          1.092548f * d.x * d.z,
          0.546274f * (d.x * d.x - d.y * d.y)};
}

float srgb_to_linear(uint8_t v) {
  const float c = float(v) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
}  // namespace

namespace detail {

// GL's cube face orientations (the OpenGL specification's table of major axes): face order
// +X -X +Y -Y +Z -Z, sc and tc in -1..1 across the face with t's first row first.
glm::vec3 cube_direction(int face, float sc, float tc) {
  glm::vec3 d;
  switch (face) {
    case 0: d = {1, -tc, -sc}; break;
    case 1: d = {-1, -tc, sc}; break;
    case 2: d = {sc, 1, tc}; break;
    case 3: d = {sc, -1, -tc}; break;
    case 4: d = {sc, -tc, 1}; break;
    default: d = {-sc, -tc, -1}; break;
  }
  return glm::normalize(d);
}

void add_sample(SkyLight& s, glm::vec3 dir, glm::vec3 radiance, float solid_angle) {
  const auto y = basis(dir);
  for (int i = 0; i < 9; ++i) s.sh[size_t(i)] += radiance * (y[size_t(i)] * solid_angle);
}

void finish(SkyLight& s) {
  // Convolution with the clamped cosine (A0 = pi, A1 = 2pi/3, A2 = pi/4), divided by pi.
  const float band[9] = {1.0f, 2.0f / 3, 2.0f / 3, 2.0f / 3, 0.25f, 0.25f, 0.25f, 0.25f, 0.25f};
  for (int i = 0; i < 9; ++i) s.sh[size_t(i)] *= band[i];
  s.valid = true;
}

}  // namespace detail

glm::vec3 SkyLight::eval(glm::vec3 n) const {
  const auto y = basis(n);
  glm::vec3 e(0.0f);
  for (int i = 0; i < 9; ++i) e += sh[size_t(i)] * y[size_t(i)];
  return glm::max(e, glm::vec3(0.0f));
}

SkyLight sky_light_from_faces(const std::array<std::vector<uint8_t>, 6>& faces, uint32_t size, bool srgb) {
  if (size == 0) return {};
  for (const auto& f : faces)
    if (f.size() != size_t(size) * size * 4) return {};
  SkyLight s;
  detail::for_each_cube_texel(int(size), [&](int face, int x, int y, glm::vec3 dir, float solid_angle) {
    // Below the horizon lies the ground, whose bounce FrameState adds; what the faces show there
    // (haze painted in for the eye, past the terrain's edge) is no light on surfaces.
    if (dir.y <= 0.0f) return;
    const uint8_t* c = &faces[size_t(face)][(size_t(y) * size + size_t(x)) * 4];
    const glm::vec3 radiance = srgb ? glm::vec3(srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]))
                                    : glm::vec3(c[0], c[1], c[2]) / 255.0f;
    detail::add_sample(s, dir, radiance, solid_angle);
  });
  detail::finish(s);
  return s;
}

SkyLight sky_light_from_cubemap(const pack::Pack& p, uint32_t texture) {
  const auto textures = p.table<pack::Texture>();
  if (texture >= textures.size()) return {};
  const pack::Texture& t = textures[texture];
  if (!(t.flags & pack::kTextureCubemap) || t.face_count != 6 || t.width != t.height) return {};
  uint32_t mip = 0;
  while (mip + 1 < t.mip_count && pack::mip_extent(t.width, mip) > 32) ++mip;
  const uint32_t size = pack::mip_extent(t.width, mip);
  std::array<std::vector<uint8_t>, 6> faces;
  for (int face = 0; face < 6; ++face) {
    const auto chunk = p.texture_mip(texture, uint32_t(face), mip);
    if (!chunk) return {};
    if (!pack::decode_texels(pack::TextureFormat(t.format), size, size, p.stored(*chunk), faces[size_t(face)])) return {};
  }
  return sky_light_from_faces(faces, size, t.flags & pack::kTextureSrgb);
}

}  // namespace meadow::view
