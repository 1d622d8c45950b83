// F1: the window's panel (panel.h builds it), drawn over everything, after the overlay, by
// ImGui's own OpenGL 3 backend.
#pragma once

#include "passes/pass.h"

struct ImDrawData;

namespace meadow::view {

class PanelPass {
 public:
  void run(PassContext& c, ImDrawData* panel);
};

}  // namespace meadow::view
