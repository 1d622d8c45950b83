#include "passes/cutout.h"

#include "interface.h"

namespace meadow::view {

void CutoutPass::run(PassContext& c, const ScenePrograms& programs, const DrawList& list) {
  c.begin(c.lit({}, {{MEADOW_TEX_BASE, 0}}));  // base colour through each texture's own filtering
  c.draw(list, pack::AlphaMode::Cutout, programs.mesh.id(), {.depth_compare = DepthCompare::Equal, .depth_write = Switch::Off});
  c.draw(list, pack::AlphaMode::Blend, programs.mesh.id(), {.depth_write = Switch::Off, .blend = BlendMode::Alpha});
}

}  // namespace meadow::view
