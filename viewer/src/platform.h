// Where frames go: a GLFW window with an OpenGL 4.5 core context, or (headless) an EGL
// surfaceless context with no X at all. Either way the renderer draws into its own
// framebuffer; the platform only provides the context, input and presentation.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/runtime.h"

struct GLFWwindow;

namespace meadow::view {

struct PlatformSettings {
  bool headless = false;
  int width = 1280, height = 720;
  bool vsync = true;
  std::string title = "Meadow";
};

class Platform {
 public:
  virtual ~Platform() = default;
  // Creates the context and loads GL. On failure returns null and says why in `error`.
  static std::unique_ptr<Platform> create(const PlatformSettings& settings, std::string& error);

  virtual bool headless() const = 0;
  virtual bool should_close() const = 0;
  // Polls events: key presses go to `on_key`; held keys and mouse motion into `input`.
  virtual void poll(InputState& input, const std::function<void(Key)>& on_key) = 0;
  // Reads the window's events in the middle of a frame: should_close() sees a closed window;
  // key presses wait for the next poll(). Nothing to do headless.
  virtual void pump() {}
  virtual void set_mouse_capture(bool captured) = 0;
  // Size of the visible surface (the window's framebuffer; the requested size headless).
  virtual void drawable_size(int& w, int& h) const = 0;
  // Shows the frame (window) or does nothing (headless).
  virtual void present() = 0;
  // Paths dropped on the window since the last call (none headless).
  virtual std::vector<std::string> take_dropped() { return {}; }
  // The window, for the panel's ImGui backend (panel.h) to share; null headless.
  virtual GLFWwindow* glfw_window() const { return nullptr; }
};

}  // namespace meadow::view
