#include "runtime/pipeline_desc.h"

namespace meadow::view {

namespace {
bool on(Switch s, bool fallback) { return s == Switch::Default ? fallback : s == Switch::On; }
}  // namespace

PipelineState resolve(const PipelineDesc& d) {
  PipelineState s;
  s.depth_test = d.depth_compare != DepthCompare::Off;
  s.depth_compare = d.depth_compare == DepthCompare::Default || d.depth_compare == DepthCompare::Off
                        ? DepthCompare::Less
                        : d.depth_compare;
  s.depth_write = s.depth_test && on(d.depth_write, true);
  s.color_write = on(d.color_write, true);
  s.blend = d.blend == BlendMode::Default ? BlendMode::Off : d.blend;
  s.cull = d.cull == CullMode::Default ? CullMode::Back : d.cull;
  s.fill = d.fill == FillMode::Default ? FillMode::Solid : d.fill;
  s.alpha_to_coverage = on(d.alpha_to_coverage, false);
  s.depth_clamp = on(d.depth_clamp, false);
  s.slope_bias = d.slope_bias;
  s.constant_bias = d.constant_bias;
  return s;
}

}  // namespace meadow::view
