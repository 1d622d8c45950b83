// The sky's light on surfaces: the irradiance of a sky cubemap as nine spherical-harmonic
// coefficients (Ramamoorthi and Hanrahan's order-2 fit, accurate to a few percent for diffuse
// light), so every surface is lit by the sky it faces: bright and warm from the horizon towards
// the sun, blue from the zenith, nothing from below the horizon, whatever the cube shows there
// (the ground's own bounce is added per frame, see FrameState). No GL: computed from the pack's
// mip data.
#pragma once

#include <array>
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>

#include "meadow/pack/reader.h"

namespace meadow::view {

struct SkyLight {
  // Coefficients of E(n) / pi (the radiance a white diffuse surface facing n reflects), in the
  // order Y00, Y1-1 (y), Y10 (z), Y11 (x), Y2-2 (xy), Y2-1 (yz), Y20, Y21 (xz), Y22.
  std::array<glm::vec3, 9> sh{};
  bool valid = false;

  glm::vec3 eval(glm::vec3 n) const;
};

// From cubemap `texture` of `pack` (six faces, sRGB or linear, in any format decode_texels
// reads), read at its first mip of at most 32 texels a side. Invalid when the texture is not a
// cubemap or that mip cannot be decoded.
SkyLight sky_light_from_cubemap(const pack::Pack& pack, uint32_t texture);

// From six decoded faces (RGBA8, `size` texels a side, GL's face order). Only the directions
// above the horizon light: below it is the ground, whatever the faces show there.
SkyLight sky_light_from_faces(const std::array<std::vector<uint8_t>, 6>& faces, uint32_t size, bool srgb);

// Evaluates a radiance function given per direction (for tests and for other sources).
template <class Radiance>
SkyLight sky_light_from_function(Radiance&& radiance, int size = 16);

// ---- Implementation of the template ----
namespace detail {
void add_sample(SkyLight& s, glm::vec3 dir, glm::vec3 radiance, float solid_angle);
void finish(SkyLight& s);
glm::vec3 cube_direction(int face, float sc, float tc);

// Calls texel(face, x, y, direction, solid angle) for every texel of a cube `size` a side.
template <class Texel>
void for_each_cube_texel(int size, Texel&& texel) {
  for (int face = 0; face < 6; ++face)
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const float sc = 2.0f * (float(x) + 0.5f) / float(size) - 1.0f, tc = 2.0f * (float(y) + 0.5f) / float(size) - 1.0f;
        const float d2 = 1.0f + sc * sc + tc * tc;
        texel(face, x, y, cube_direction(face, sc, tc), 4.0f / float(size * size) / (d2 * std::sqrt(d2)));
      }
}
}  // namespace detail

template <class Radiance>
SkyLight sky_light_from_function(Radiance&& radiance, int size) {
  SkyLight s;
  detail::for_each_cube_texel(size, [&](int, int, int, glm::vec3 dir, float solid_angle) {
    detail::add_sample(s, dir, radiance(dir), solid_angle);
  });
  detail::finish(s);
  return s;
}

}  // namespace meadow::view
