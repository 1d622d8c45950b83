#include "runtime/pipeline_desc.h"

namespace meadow::view {

namespace {
bool on(Switch s, bool fallback) { return s == Switch::Default ? fallback : s == Switch::On; }

DepthFunc depth_func(DepthCompare c, DepthOrder order) {
  const bool reversed = order != DepthOrder::Standard;
  switch (c) {
    case DepthCompare::NearerOrEqual: return reversed ? DepthFunc::GreaterEqual : DepthFunc::LessEqual;
    case DepthCompare::Equal: return DepthFunc::Equal;
    case DepthCompare::Always: return DepthFunc::Always;
    default: return reversed ? DepthFunc::Greater : DepthFunc::Less;  // Default, Nearer, Off
  }
}
}  // namespace

PipelineState resolve(const PipelineDesc& d) {
  PipelineState s;
  s.depth_test = d.depth_compare != DepthCompare::Off;
  s.depth_func = depth_func(d.depth_compare, d.depth_order);
  s.depth_write = s.depth_test && on(d.depth_write, true);
  s.color_write = on(d.color_write, true);
  s.blend = d.blend == BlendMode::Default ? BlendMode::Off : d.blend;
  s.cull = d.cull == CullMode::Default ? CullMode::Back : d.cull;
  s.fill = d.fill == FillMode::Default ? FillMode::Solid : d.fill;
  s.alpha_to_coverage = on(d.alpha_to_coverage, false);
  s.depth_clamp = on(d.depth_clamp, false);
  s.slope_bias = d.slope_bias;
  s.constant_bias = d.constant_bias;
  s.front_clockwise = s.clip_plane = on(d.mirrored, false);
  return s;
}

}  // namespace meadow::view
