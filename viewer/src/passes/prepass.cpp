#include "passes/prepass.h"

#include "interface.h"

namespace meadow::view {

bool PrepassPass::init(std::string&) {
  alpha_test_ = gl::make_sampler(GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, GL_REPEAT);
  return true;
}

// Opaque geometry near to far with an empty shader, then cutout geometry (leaves, cards) with a
// shader that only runs the alpha test. With multisampling the alpha test becomes alpha to
// coverage: each sample of a card's edge is covered or not by its alpha, which smooths the cut.
// Coverage is decided here, so the shading passes' EQUAL test applies it sample by sample.
// Wireframe and points (`solid` false) show the triangles themselves: a card is whole there,
// its cutout not applied.
//
// The prepass begins the camera's frame: it clears its colour to black and its depth to far.
// The alpha test decides coverage with a trilinear sampler, not the textures' anisotropic
// filtering: llvmpipe's anisotropic filter (Mesa 22.3) can spend seconds on a frame of cards,
// and a cut edge gains nothing from it. The shading passes still filter colour anisotropically
// (but not on a software renderer: see Renderer::init).
void PrepassPass::run(PassContext& c, const ScenePrograms& programs, const DrawList& list, bool solid, int samples) {
  c.begin({c.camera, {.color = true, .depth = true, .depth_value = far_depth(DepthOrder::Reversed)}, {},
           {{MEADOW_TEX_BASE, alpha_test_.id()}}});
  const PipelineDesc depth_only{.color_write = Switch::Off};
  c.draw(list, pack::AlphaMode::Opaque, programs.depth_opaque.id(), depth_only);
  if (!solid) {
    c.draw(list, pack::AlphaMode::Cutout, programs.depth_opaque.id(), depth_only);
    return;
  }
  if (samples > 1) {
    PipelineDesc coverage = depth_only;
    coverage.alpha_to_coverage = Switch::On;
    c.draw_depth(list, pack::AlphaMode::Cutout, programs.depth_coverage.id(), coverage);
  } else {
    c.draw_depth(list, pack::AlphaMode::Cutout, programs.depth_cutout.id(), depth_only);
  }
}

}  // namespace meadow::view
