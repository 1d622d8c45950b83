// The window's panel (F1): Dear ImGui over the same state the keys change. Its widgets read
// the controls' PanelValues and hand back what they made of them (ViewControls::edit); the
// panel keeps nothing of its own but the frame times it plots. A window only: headless frames
// have none, so their pictures are what they were.
#pragma once

#include <memory>

#include "runtime/panel.h"

struct ImDrawData;

namespace meadow::view {

class Platform;
class ViewControls;

class Panel {
 public:
  // ImGui on the platform's window and its GL context (current): null headless, or when the
  // backends cannot start (said on stderr; the viewer goes on without a panel).
  static std::unique_ptr<Panel> create(Platform& platform);
  ~Panel();
  Panel(const Panel&) = delete;
  Panel& operator=(const Panel&) = delete;

  // Whether a key pressed, or held, is the viewer's: not while the panel takes the keyboard (a
  // value typed into a slider, Ctrl+click).
  bool passes_keys() const;
  // Held keys stay the panel's while it takes the keyboard; the mouse's motion while it takes
  // the mouse (the cursor over it). A captured mouse (TAB) is never the panel's.
  void filter(InputState& input) const;

  // The frame's panel, built from `view` and changing it: what the panel pass draws, or null
  // when it is hidden (F1). `frame_ms`: the time since the last frame, for the plot.
  ImDrawData* build(ViewControls& view, float frame_ms);

 private:
  Panel() = default;
  FrameTimes times_;
  bool started_glfw_ = false, started_gl_ = false;
};

}  // namespace meadow::view
