// Which lamps (point lights) cast shadows this frame and which of their maps are redrawn; and
// the six views of a lamp's cube map. No GL: passes/lamp_shadows.h draws what this plans.
//
// A lamp's map is a cube of six 90-degree views from the lamp, each holding the distance to
// the nearest caster over the lamp's range (shaders/lamp_depth.frag). A map is drawn when its
// lamp takes a layer and then only when something in its range moves: a rig (the balloon, a boat)
// that is or was in range and moved, or, while the wind blows, the trees in range. Their
// sway is the coarser update: of the maps that hold swaying trees, one is redrawn a frame,
// the one drawn longest ago.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <span>

#include <meadow/pack/format.h>

#include "runtime/runtime.h"

namespace meadow::view {

// As shaders/interface.h has them (MEADOW_LAMP_SHADOWS, MEADOW_LAMP_FIXTURE,
// MEADOW_MAX_POINT_LIGHTS; the renderer checks): lamps with maps at once, the metres about a
// lamp that are its own fixture, and the frame's lamps.
inline constexpr int kLampShadows = 4;
inline constexpr float kLampFixture = 0.5f;
inline constexpr int kMaxLamps = 8;
inline constexpr float kLampNear = 0.05f;  // the cube's near plane (m): well inside the fixture

// The world to each face's clip space (z 0..1), in the order and orientation of a GL cube map's
// faces (+x, -x, +y, -y, +z, -z), out to `range` metres.
std::array<glm::mat4, 6> lamp_cube_views(const glm::vec3& position, float range);

// A lamp of the frame as the plan sees it.
struct LampInView {
  glm::vec3 position{0.0f};
  float range = 0;
  bool moved = false;  // a rig in its range (now or when last drawn) moved since last frame
  bool sways = false;  // trees stand in its range and the wind blows
};

// A layer of the maps: the lamp it holds and when it was drawn.
struct LampLayer {
  bool held = false;
  glm::vec3 position{0.0f};
  float range = 0;
  bool drawn = false;      // holds a drawing of the current scene
  uint64_t drawn_frame = 0;
};

struct LampShadowPlan {
  std::array<int, kMaxLamps> layer;  // each lamp's layer; -1: it casts none
  std::array<bool, kLampShadows> due{};             // layers drawn this frame
  LampShadowPlan() { layer.fill(-1); }
};

// Gives layers to the lamps whose range meets one of `views` (the camera's frustum, and the
// lake's mirrored one while it is drawn), nearest to `eye` first, kLampShadows at most; a lamp
// keeps the layer it had. A layer is due when its lamp is new to it or the layer is not drawn
// (the scene changed: invalidate by clearing `drawn`), when its lamp's rig moved, and (one a
// frame) when its lamp's trees sway. A layer whose lamp is out of view when its rig moves is
// redrawn when the lamp comes back. Updates `layers` as if the due ones were drawn at `frame`.
LampShadowPlan plan_lamp_shadows(std::span<const LampInView> lamps, std::span<const Frustum> views, const glm::vec3& eye,
                                 std::array<LampLayer, kLampShadows>& layers, uint64_t frame);

// Whether a box meets a lamp's range (its sphere).
bool in_lamp_range(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& lamp, float range);

// Whether a trees pack's instances put a tree that a lamp's map draws in its range: not one a
// dense forest's thinning leaves out of every shadow view (runtime/thinning.h, by `ranks`; empty
// when thinning is off), which casts nothing there however its crown sways.
bool casting_trees_in_range(std::span<const pack::Instance> instances, std::span<const uint8_t> ranks,
                            const glm::vec3& lamp, float range);

}  // namespace meadow::view
