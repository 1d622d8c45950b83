// The GL pipeline state a pass (or one group of its draws) needs, as a small description whose
// zero value is the default, the way sokol_gfx's pipeline descs work: a pass names only what it
// changes, and resolve() turns the description into the whole, concrete state that the GL layer
// applies in one call (gl::StateCache). No GL here, so tests check the rules without a context.
#pragma once

#include <cstdint>

namespace meadow::view {

// Which way a depth buffer runs. The camera's is reversed, near 1 and far 0 (runtime.h,
// camera_projection): a float depth buffer then keeps its precision out to the far plane, where
// a standard one, near 0 and far 1, has none left a kilometre out. The shadow maps and the sky
// occluder are orthographic, their depth linear, and stay standard (their compare samplers and
// biases are written for that). Default means Reversed, the camera's passes being most of them.
enum class DepthOrder : uint8_t { Default, Reversed, Standard };
// What passes the depth test, said the same way for either order: Nearer, and NearerOrEqual,
// become LESS and LEQUAL on a standard buffer, GREATER and GEQUAL on a reversed one.
// Default means Nearer.  Off: no depth test at all (and so no depth writes).
enum class DepthCompare : uint8_t { Default, Nearer, NearerOrEqual, Equal, Always, Off };
// The GL depth function itself, in the resolved state.
enum class DepthFunc : uint8_t { Less, LessEqual, Greater, GreaterEqual, Equal, Always };
// Default means Off. Alpha: src*a + dst*(1-a). Additive: src*a + dst. Premultiplied: src + dst*(1-a).
enum class BlendMode : uint8_t { Default, Off, Alpha, Additive, Premultiplied };
// Default means Back.
enum class CullMode : uint8_t { Default, Back, Front, None };
// Default means Solid.
enum class FillMode : uint8_t { Default, Solid, Lines, Points };
// A switch whose default is spelled out where it is used.
enum class Switch : uint8_t { Default, On, Off };

struct PipelineDesc {
  DepthCompare depth_compare = DepthCompare::Default;
  DepthOrder depth_order = DepthOrder::Default;  // the bound depth buffer's
  Switch depth_write = Switch::Default;        // default on
  Switch color_write = Switch::Default;        // default on
  BlendMode blend = BlendMode::Default;
  CullMode cull = CullMode::Default;
  FillMode fill = FillMode::Default;
  Switch alpha_to_coverage = Switch::Default;  // default off
  Switch depth_clamp = Switch::Default;        // default off; shadow casters behind the near plane
  float slope_bias = 0, constant_bias = 0;     // polygon offset; both 0: none
  // Default off. On: the view mirrors the world (the lake's reflection), so its triangles wind
  // the other way round on screen: front faces are clockwise, and it clips away what lies past
  // its plane (gl_ClipDistance[0], which mesh.vert writes from the pass's plane).
  Switch mirrored = Switch::Default;
};

// Every piece of state made concrete. Two equal states need no GL call between them.
struct PipelineState {
  bool depth_test = true;
  DepthFunc depth_func = DepthFunc::Greater;  // without a depth test: what Nearer would be
  bool depth_write = true;
  bool color_write = true;
  BlendMode blend = BlendMode::Off;  // never Default
  CullMode cull = CullMode::Back;    // never Default
  FillMode fill = FillMode::Solid;   // never Default
  bool alpha_to_coverage = false;
  bool depth_clamp = false;
  float slope_bias = 0, constant_bias = 0;
  bool front_clockwise = false;  // front faces wind clockwise on screen
  bool clip_plane = false;       // gl_ClipDistance[0] clips
  bool operator==(const PipelineState&) const = default;
};

// The concrete state a description asks for. Without a depth test GL writes no depth, and the
// resolved state says so.
PipelineState resolve(const PipelineDesc& desc);

// The depth a buffer of that order is cleared to: its far end, which everything drawn is nearer
// than.
constexpr float far_depth(DepthOrder order) { return order == DepthOrder::Standard ? 1.0f : 0.0f; }

}  // namespace meadow::view
