// The GL pipeline state a pass (or one group of its draws) needs, as a small description whose
// zero value is the default, the way sokol_gfx's pipeline descs work: a pass names only what it
// changes, and resolve() turns the description into the whole, concrete state that the GL layer
// applies in one call (gl::StateCache). No GL here, so tests check the rules without a context.
#pragma once

#include <cstdint>

namespace meadow::view {

// Default means: depth test on, LESS.  Off: no depth test at all (and so no depth writes).
enum class DepthCompare : uint8_t { Default, Less, LessEqual, Equal, Always, Off };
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
  Switch depth_write = Switch::Default;        // default on
  Switch color_write = Switch::Default;        // default on
  BlendMode blend = BlendMode::Default;
  CullMode cull = CullMode::Default;
  FillMode fill = FillMode::Default;
  Switch alpha_to_coverage = Switch::Default;  // default off
  Switch depth_clamp = Switch::Default;        // default off; shadow casters behind the near plane
  float slope_bias = 0, constant_bias = 0;     // polygon offset; both 0: none
};

// Every piece of state made concrete. Two equal states need no GL call between them.
struct PipelineState {
  bool depth_test = true;
  DepthCompare depth_compare = DepthCompare::Less;  // never Default or Off
  bool depth_write = true;
  bool color_write = true;
  BlendMode blend = BlendMode::Off;  // never Default
  CullMode cull = CullMode::Back;    // never Default
  FillMode fill = FillMode::Solid;   // never Default
  bool alpha_to_coverage = false;
  bool depth_clamp = false;
  float slope_bias = 0, constant_bias = 0;
  bool operator==(const PipelineState&) const = default;
};

// The concrete state a description asks for. Without a depth test GL writes no depth, and the
// resolved state says so.
PipelineState resolve(const PipelineDesc& desc);

}  // namespace meadow::view
