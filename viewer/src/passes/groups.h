// Drawing a draw list's groups, as every pass that draws the scene does: a multi-draw a group
// (one pack, geometry and material), its geometry, batch and material tables and base texture
// bound, in the pass's pipeline state (a double-sided material drawn without culling). On a
// software rasterizer the drawer also settles: it waits for what was binned so far (see
// groups.cpp).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "draw_list.h"
#include "gl.h"
#include "runtime/pipeline_desc.h"

namespace meadow::view {

// What a draw's programs read of a material's base texture: all of it, or only its alpha (the
// depth passes' alpha test), which a cutout material's texture has on its own as well on a
// software renderer (GpuTexture::mask, runtime/alpha_mask.h; the texture itself otherwise).
enum class BaseTexture { Colour, Alpha };

class GroupDrawer {
 public:
  static constexpr uint64_t kSettleTriangles = 10000;

  // `software`: the context rasterizes on the CPU; `white`: a 1x1 white texture, for materials
  // whose base texture has not arrived.
  void init(bool software, GLuint white) {
    software_ = software;
    white_ = white;
  }
  // Called each time the rasterizer has been waited for (it must issue no GL calls).
  void set_on_settle(std::function<void()> f) { on_settle_ = std::move(f); }

  // Draws the groups of `list` of one alpha mode (all when `only` is empty) with `program`,
  // counting each multi-draw in `draw_calls`; settles every `settle_every` triangles and
  // around a group that large. `base`: what `program` reads of the base texture.
  void draw(gl::StateCache& state, uint64_t& draw_calls, const DrawList& list, std::optional<pack::AlphaMode> only,
            GLuint program, const PipelineDesc& desc, uint64_t settle_every = kSettleTriangles,
            BaseTexture base = BaseTexture::Colour);
  // On a software rasterizer, waits until the triangles binned so far are drawn.
  void settle();

 private:
  bool software_ = false;
  GLuint white_ = 0;
  uint64_t unsettled_triangles_ = 0;  // drawn since the last settle()
  std::function<void()> on_settle_;
};

}  // namespace meadow::view
