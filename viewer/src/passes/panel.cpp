#include "passes/panel.h"

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

namespace meadow::view {

void PanelPass::run(PassContext& c, ImDrawData* panel) {
  c.begin({c.camera, {}, {}, {}});
  // The backend sets the pipeline it needs (blending, scissor, its program, buffers and font
  // texture) behind the state cache's back, and puts back most of what it found: the cache
  // forgets what it knew. ImGui's colours are sRGB already: written as they are into the sRGB
  // frame, not encoded again.
  glDisable(GL_FRAMEBUFFER_SRGB);
  ImGui_ImplOpenGL3_RenderDrawData(panel);
  glEnable(GL_FRAMEBUFFER_SRGB);
  c.state.invalidate();
  for (int i = 0; i < panel->CmdListsCount; ++i) c.draw_calls += uint64_t(panel->CmdLists[i]->CmdBuffer.Size);
}

}  // namespace meadow::view
