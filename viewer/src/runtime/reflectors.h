// The mirrors of a scene: flat, glossy, horizontal surfaces (a lake, a pond) that the
// reflection pass mirrors the world in. Found in the packs' own tables, so an artist's scene
// needs no convention for them: a surface of Blender roughness 0.25 or less (OBJ Ns >= 562),
// opaque, level to within 5 cm and at least 2 m across in both directions, placed by no
// instance (static or model geometry). No GL here.
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <vector>

#include "meadow/pack/format.h"

namespace meadow::view {

struct Frustum;

// A level mirror: its height and the world box of its surfaces (the batches at that height).
struct Reflector {
  float height = 0;
  glm::vec3 lo{0.0f}, hi{0.0f};
};

// The Blinn-Phong exponent from which a surface mirrors its surroundings sharply enough for
// a planar reflection. mesh.frag takes the same surfaces for the reflection's (MEADOW_MIRROR_SHININESS).
inline constexpr float kMirrorShininess = 562.0f;
inline constexpr float kMirrorFlatness = 0.05f;  // m: the most a mirror's batch may rise
inline constexpr float kMirrorMinSize = 2.0f;    // m: the least it spans in x and in z

bool is_mirror_material(const pack::Material& m);

// The mirrors among a pack's batches: the LOD 0 batches of meshes no instance places
// (`instanced[m]` true for mesh m if one does), by height; batches within 1 cm of each other's
// height make one mirror.
std::vector<Reflector> find_reflectors(std::span<const pack::Mesh> meshes, std::span<const pack::Batch> batches,
                                       std::span<const pack::Material> materials, const std::vector<bool>& instanced);

// The mirror this view reflects: one in the frustum whose plane the eye is above (by more than
// a hand's width: from nearer, the reflection's clipping would cut through the eye's own
// surroundings), the nearest of them; none when none is.
std::optional<Reflector> choose_reflector(std::span<const Reflector> mirrors, const Frustum& view, const glm::vec3& eye);

// The world mirrored in the plane y = height: (x, y, z) to (x, 2 height - y, z).
glm::mat4 mirror_matrix(float height);

}  // namespace meadow::view
