#include "panel.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cstdio>

#include "platform.h"
#include "view_controls.h"

namespace meadow::view {

namespace {

// Widgets write through these, so that the values' own types stay as runtime/panel.h has them.
bool choose(const char* label, Weather& w, Weather value) {
  const bool pressed = ImGui::RadioButton(label, w == value);
  if (pressed) w = value;
  return pressed;
}

bool choose(const char* label, RenderMode& m, RenderMode value) {
  const bool pressed = ImGui::RadioButton(label, m == value);
  if (pressed) m = value;
  return pressed;
}

void sky_and_weather(PanelValues& v) {
  ImGui::SliderFloat("time of day (N)", &v.night, 0.0f, 1.0f, v.night <= 0.0f ? "day" : v.night >= 1.0f ? "night" : "%.2f night");
  ImGui::SliderFloat("sun angle (5/6)", &v.sun_angle_degrees, -180.0f, 180.0f, "%.0f deg");
  ImGui::TextUnformatted("weather");
  ImGui::SameLine();
  choose("clear", v.weather, Weather::Clear);
  ImGui::SameLine();
  choose("rain (P)", v.weather, Weather::Rain);
  ImGui::SameLine();
  choose("storm (T)", v.weather, Weather::Storm);
  ImGui::SameLine();
  choose("snow (K)", v.weather, Weather::Snow);
  ImGui::Checkbox("fog (F)", &v.fog);
  ImGui::SameLine();
  ImGui::SliderFloat("density (7/8)", &v.fog_density, 0.0f, kMaxFogDensity, "%.4f /m");
  ImGui::Checkbox("lamps (L)", &v.lamps);
}

void view_and_camera(PanelValues& v) {
  ImGui::TextUnformatted("render");
  ImGui::SameLine();
  choose("solid (3)", v.mode, RenderMode::Solid);
  ImGui::SameLine();
  choose("wireframe (1)", v.mode, RenderMode::Wireframe);
  ImGui::SameLine();
  choose("points (2)", v.mode, RenderMode::Points);
  ImGui::SliderFloat("camera speed", &v.move_speed, kSlowestMove, kFastestMove, "%.1f m/s", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("text overlay (H)", &v.overlay);
}

void frame_plot(const FrameTimes& t) {
  char caption[64];
  std::snprintf(caption, sizeof caption, "%.1f ms  (mean %.1f, max %.1f)", double(t.latest()), double(t.mean()),
                double(t.max()));
  ImGui::PlotLines("##frame times", t.values(), int(t.count()), int(t.offset()), caption, 0.0f,
                   std::max(t.max() * 1.2f, 1.0f), ImVec2(ImGui::GetContentRegionAvail().x, 60));
  ImGui::TextUnformatted("frame time, last 120 frames");
}

}  // namespace

std::unique_ptr<Panel> Panel::create(Platform& platform) {
  GLFWwindow* window = platform.glfw_window();
  if (!window) return nullptr;
  std::unique_ptr<Panel> panel(new Panel());
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // nothing written beside the viewer: the panel places itself
  ImGui::StyleColorsDark();
  // The backend's callbacks chain to the platform's, which were set first: every key still
  // reaches the platform, and passes_keys() decides whether it is the viewer's.
  panel->started_glfw_ = ImGui_ImplGlfw_InitForOpenGL(window, true);
  panel->started_gl_ = panel->started_glfw_ && ImGui_ImplOpenGL3_Init("#version 450");
  if (!panel->started_gl_) {
    std::fprintf(stderr, "meadow-view: warning: the panel's ImGui backends did not start; no panel\n");
    return nullptr;
  }
  return panel;
}

Panel::~Panel() {
  if (started_gl_) ImGui_ImplOpenGL3_Shutdown();
  if (started_glfw_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

bool Panel::passes_keys() const { return !ImGui::GetIO().WantCaptureKeyboard; }

void Panel::filter(InputState& input) const {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureKeyboard)
    for (bool& held : input.held) held = false;
  if (io.WantCaptureMouse) input.mouse_delta = glm::dvec2(0.0);
}

ImDrawData* Panel::build(ViewControls& view, float frame_ms) {
  times_.add(frame_ms);
  ImGuiIO& io = ImGui::GetIO();
  // A captured mouse looks around: the panel neither sees it nor changes the cursor.
  if (view.state().mouse_captured)
    io.ConfigFlags |= ImGuiConfigFlags_NoMouse;
  else
    io.ConfigFlags &= ~ImGuiConfigFlags_NoMouse;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  if (view.state().panel) {
    // The top right corner; the bottom right while the text overlay (H) is up, whose lines
    // reach across most of the top.
    const bool low = view.state().overlay;
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 8.0f, low ? io.DisplaySize.y - 8.0f : 8.0f), ImGuiCond_Always,
                            ImVec2(1.0f, low ? 1.0f : 0.0f));
    ImGui::SetNextWindowBgAlpha(0.8f);
    ImGui::Begin("Meadow  (F1 hides)", nullptr,
                 ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove);
    ImGui::PushItemWidth(200.0f);
    PanelValues v = view.panel_values();
    sky_and_weather(v);
    ImGui::Separator();
    view_and_camera(v);
    ImGui::Separator();
    frame_plot(times_);
    ImGui::PopItemWidth();
    ImGui::End();
    view.edit(v);
  }
  ImGui::Render();
  return view.state().panel ? ImGui::GetDrawData() : nullptr;
}

}  // namespace meadow::view
