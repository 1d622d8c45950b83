#include "platform.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstring>
#include <utility>

namespace meadow::view {

namespace {

// ---- Headless: EGL, surfaceless, Mesa ------------------------------------------------------

class HeadlessPlatform final : public Platform {
 public:
  ~HeadlessPlatform() override {
    if (display_ != EGL_NO_DISPLAY) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
      eglTerminate(display_);
    }
  }

  bool init(const PlatformSettings& s, std::string& error) {
    width_ = s.width;
    height_ = s.height;
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) return fail(error, "EGL has no eglGetPlatformDisplayEXT");
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) return fail(error, "no surfaceless EGL display (Mesa's EGL_MESA_platform_surfaceless)");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) return fail(error, "eglInitialize failed");
    if (!eglBindAPI(EGL_OPENGL_API)) return fail(error, "EGL cannot bind desktop OpenGL");
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                     EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count == 0) {
      // Surfaceless displays may offer configs without surface types.
      const EGLint any[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      if (!eglChooseConfig(display_, any, &config, 1, &count) || count == 0)
        return fail(error, "no EGL config for desktop OpenGL");
    }
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctx_attribs);
    if (context_ == EGL_NO_CONTEXT) return fail(error, "cannot create an OpenGL 4.5 core context with EGL");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      return fail(error, "cannot make the context current without a surface (EGL_KHR_surfaceless_context)");
    if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(eglGetProcAddress)))
      return fail(error, "cannot load OpenGL 4.5 functions");
    return true;
  }

  bool headless() const override { return true; }
  bool should_close() const override { return false; }
  void poll(InputState& input, const std::function<void(Key)>&) override { input.mouse_delta = glm::dvec2(0); }
  void set_mouse_capture(bool) override {}
  void drawable_size(int& w, int& h) const override {
    w = width_;
    h = height_;
  }
  // A frame is finished when it is presented, as a window's swap finishes it. Without this the
  // CPU queues frames ahead of a software rasterizer, and a reloaded pack shows several frames
  // (a second at 960x540 on llvmpipe) after it was handed over.
  void present() override { glFinish(); }

 private:
  static bool fail(std::string& error, const char* what) {
    error = what;
    return false;
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  int width_ = 0, height_ = 0;
};

// ---- A window: GLFW ------------------------------------------------------------------------

Key glfw_key(int k) {
  switch (k) {
    case GLFW_KEY_W: return Key::W;
    case GLFW_KEY_A: return Key::A;
    case GLFW_KEY_S: return Key::S;
    case GLFW_KEY_D: return Key::D;
    case GLFW_KEY_E: return Key::E;
    case GLFW_KEY_R: return Key::R;
    case GLFW_KEY_UP: return Key::Up;
    case GLFW_KEY_DOWN: return Key::Down;
    case GLFW_KEY_LEFT: return Key::Left;
    case GLFW_KEY_RIGHT: return Key::Right;
    case GLFW_KEY_TAB: return Key::Tab;
    case GLFW_KEY_C: return Key::C;
    case GLFW_KEY_N: return Key::N;
    case GLFW_KEY_F: return Key::F;
    case GLFW_KEY_L: return Key::L;
    case GLFW_KEY_M: return Key::M;
    case GLFW_KEY_P: return Key::P;
    case GLFW_KEY_K: return Key::K;
    case GLFW_KEY_T: return Key::T;
    case GLFW_KEY_H: return Key::H;
    case GLFW_KEY_ESCAPE: return Key::Escape;
    case GLFW_KEY_F1: return Key::F1;
    default:
      if (k >= GLFW_KEY_0 && k <= GLFW_KEY_9) return Key(int(Key::Num0) + (k - GLFW_KEY_0));
      if (k >= GLFW_KEY_KP_0 && k <= GLFW_KEY_KP_9) return Key(int(Key::Num0) + (k - GLFW_KEY_KP_0));
      return Key::Unknown;
  }
}

class WindowPlatform final : public Platform {
 public:
  ~WindowPlatform() override {
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
  }

  bool init(const PlatformSettings& s, std::string& error) {
    if (!glfwInit()) {
      error = "cannot initialize GLFW (is there a display? use --headless without one)";
      return false;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(s.width, s.height, s.title.c_str(), nullptr, nullptr);
    if (!window_) {
      error = "cannot create an OpenGL 4.5 core window";
      return false;
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(s.vsync ? 1 : 0);
    if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress))) {
      error = "cannot load OpenGL 4.5 functions";
      return false;
    }
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
      auto* self = static_cast<WindowPlatform*>(glfwGetWindowUserPointer(w));
      const Key k = glfw_key(key);
      if (k == Key::Unknown) return;
      if (action == GLFW_PRESS) {
        self->held_[int(k)] = true;
        if (self->on_key_)
          self->on_key_(k);
        else
          self->pending_.push_back(k);  // read by pump(), in a frame: handled by the next poll()
      } else if (action == GLFW_RELEASE) {
        self->held_[int(k)] = false;
      }
    });
    glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) {
      auto* self = static_cast<WindowPlatform*>(glfwGetWindowUserPointer(w));
      for (int i = 0; i < count; ++i) self->dropped_.emplace_back(paths[i]);
    });
    glfwGetCursorPos(window_, &last_mouse_.x, &last_mouse_.y);
    return true;
  }

  bool headless() const override { return false; }
  bool should_close() const override { return glfwWindowShouldClose(window_); }
  void poll(InputState& input, const std::function<void(Key)>& on_key) override {
    for (Key k : std::exchange(pending_, {})) on_key(k);
    on_key_ = on_key;
    glfwPollEvents();
    on_key_ = nullptr;
    std::memcpy(input.held, held_, sizeof held_);
    glm::dvec2 m;
    glfwGetCursorPos(window_, &m.x, &m.y);
    input.mouse_delta = m - last_mouse_;
    last_mouse_ = m;
  }
  void pump() override { glfwPollEvents(); }
  void set_mouse_capture(bool captured) override {
    glfwSetInputMode(window_, GLFW_CURSOR, captured ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
    glfwGetCursorPos(window_, &last_mouse_.x, &last_mouse_.y);
  }
  void drawable_size(int& w, int& h) const override { glfwGetFramebufferSize(window_, &w, &h); }
  void present() override { glfwSwapBuffers(window_); }
  std::vector<std::string> take_dropped() override { return std::exchange(dropped_, {}); }
  GLFWwindow* glfw_window() const override { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
  std::vector<std::string> dropped_;
  std::vector<Key> pending_;  // pressed while pump() read the events
  bool held_[int(Key::Count)] = {};
  glm::dvec2 last_mouse_{0.0};
  std::function<void(Key)> on_key_;
};

}  // namespace

std::unique_ptr<Platform> Platform::create(const PlatformSettings& s, std::string& error) {
  if (s.headless) {
    auto p = std::make_unique<HeadlessPlatform>();
    if (!p->init(s, error)) return nullptr;
    return p;
  }
  auto p = std::make_unique<WindowPlatform>();
  if (!p->init(s, error)) return nullptr;
  return p;
}

}  // namespace meadow::view
