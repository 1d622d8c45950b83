// The frame loop: each frame asks the parts of a run (the scene's packs, the controls, the
// script, the drop handler, the recorder) in turn, then draws.
#include "viewer.h"

#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>

#include "drop_cook.h"
#include "frame_recorder.h"
#include "panel.h"
#include "platform.h"
#include "renderer.h"
#include "runtime/sources.h"
#include "scene_session.h"
#include "scripted_input.h"
#include "stop.h"
#include "thunder.h"
#include "view_controls.h"

namespace fs = std::filesystem;

namespace meadow::view {

namespace {

constexpr int kOk = 0, kFailed = 1, kNoContext = 3;  // 2, usage, is main()'s
using Clock = std::chrono::steady_clock;

// One run's frames, from the first to the outputs written after the last.
class FrameLoop {
 public:
  FrameLoop(const ViewerSettings& st, Platform& platform, Renderer& renderer, Panel* panel, const fs::path& scene,
            const fs::path& cache_root, Clock::time_point start)
      : st_(st), platform_(platform), renderer_(renderer), panel_(panel), session_(scene), view_(st.camera), drops_(cache_root),
        script_(st), recorder_(st, start), start_(start), sim_time_(st.start_time) {
    view_.set_seed(st.seed);
    view_.set_wind(st.wind);
  }

  // Draws frames until the viewer is closed, stopped or has counted its frames, then writes
  // its outputs. The exit code.
  int run();

 private:
  enum class Gate { Draw, Wait, Fail };
  Gate headless_gate(ScenePacks& packs);
  bool frame(ScenePacks& packs, Clock::time_point frame_start, float dt);
  bool draw();
  int finish();

  const ViewerSettings& st_;
  Platform& platform_;
  Renderer& renderer_;
  Panel* panel_;  // the window's (F1); null headless
  SceneSession session_;
  ViewControls view_;
  DropAndCook drops_;
  ScriptedInput script_;
  FrameRecorder recorder_;
  ThunderLog thunder_{!st_.headless};
  Clock::time_point start_;
  float sim_time_;
  float real_dt_ = 0;  // s since the frame before, for the panel's plot
};

int FrameLoop::run() {
  const auto on_scene = [this](const pack::Pack& p) { view_.take_scene(p, recorder_.before_first_frame()); };
  auto last_frame = Clock::now();
  while (!view_.quit() && !platform_.should_close() && !stop::requested()) {
    const auto frame_start = Clock::now();
    real_dt_ = std::chrono::duration<float>(frame_start - last_frame).count();
    last_frame = frame_start;
    const float dt = script_.step(real_dt_);

    // In a window, one pack joins the scene a frame: the scene pack (sky, camera) shows at
    // once, and each other pack's uploads and first draw (which a software rasterizer
    // spends compiling shader variants on) get a frame of their own.
    if (session_.open_pending(renderer_)) view_.forget_scene();
    ScenePacks& packs = session_.packs();
    packs.poll(renderer_, on_scene, st_.headless ? std::numeric_limits<size_t>::max() : 1);
    if (st_.headless) {
      if (const Gate gate = headless_gate(packs); gate != Gate::Draw) {
        if (gate == Gate::Fail) return kFailed;
        last_frame = Clock::now();
        continue;
      }
    }
    if (!frame(packs, frame_start, dt)) return kFailed;
    if (st_.headless && packs.failed()) return kFailed;
    if (script_.done(recorder_.counted())) break;
  }
  return finish();
}

// Headless, a frame is drawn only once everything it shows is in: frames drawn while packs
// stream in would be thrown away, and each costs as much as a counted one.
FrameLoop::Gate FrameLoop::headless_gate(ScenePacks& packs) {
  renderer_.upload(std::numeric_limits<uint64_t>::max());
  if (packs.settled() && !renderer_.uploads_pending()) return Gate::Draw;
  if (packs.failed()) return Gate::Fail;
  // Nothing loadable: give up rather than wait forever.
  if (!packs.have_scene() && !packs.busy() && Clock::now() - start_ > std::chrono::seconds(30)) {
    std::fprintf(stderr, "%s: error: no scene pack arrived\n", session_.scene_file().c_str());
    return Gate::Fail;
  }
  packs.wait(std::chrono::milliseconds(100));
  return Gate::Wait;
}

// One frame: input, the camera, drawing, and what the frame leaves behind. False when the run
// has failed (said on stderr).
bool FrameLoop::frame(ScenePacks& packs, Clock::time_point frame_start, float dt) {
  // Input: the platform's keys (those the panel leaves), then one scripted key per counted frame.
  platform_.poll(view_.input(), [this](Key k) {
    if (!panel_ || panel_->passes_keys()) view_.press(k, platform_);
  });
  if (panel_) panel_->filter(view_.input());
  if (auto next = drops_.update(platform_.take_dropped())) session_.open_next(*next);
  const bool loaded = packs.settled() && !renderer_.uploads_pending();
  const bool counting = loaded || !st_.headless;
  if (counting) {
    if (const std::optional<Key> k = script_.next_press()) view_.press(*k, platform_);
    script_.hold(view_.input());
  }
  view_.take_ground(renderer_.pack_of(pack::pack_file_name(pack::PackKind::Static)));
  view_.move(dt, counting, script_.view(recorder_.counted()));
  if (!draw()) return false;
  recorder_.drawn(packs.have_scene(), loaded);
  if (counting) {
    if (!recorder_.record(renderer_, script_.last_frame(recorder_.counted()), frame_start)) return false;
    thunder_.update(view_.environment(), sim_time_ + dt);  // the weather has moved on by dt
    sim_time_ += dt;
  }
  platform_.present();
  session_.report_shown(renderer_);
  return true;
}

// Uploads within the frame's budget, follows the window's size, draws and shows the frame.
bool FrameLoop::draw() {
  renderer_.upload(16ull << 20);
  int w = st_.width, h = st_.height;
  platform_.drawable_size(w, h);
  if ((w != renderer_.width() || h != renderer_.height()) && w > 0 && h > 0) renderer_.resize(w, h);

  // The panel first: what its widgets change shows in this frame.
  ImDrawData* panel = panel_ ? panel_->build(view_, real_dt_ * 1000.0f) : nullptr;
  const pack::Pack* rigs = renderer_.pack_of(pack::pack_file_name(pack::PackKind::Balloon));
  FrameInput fi = view_.frame_input(renderer_.width(), renderer_.height(), sim_time_, rigs);
  if (view_.state().overlay)
    fi.overlay_lines = overlay_lines(view_.state(), {recorder_.last_cpu_ms(), recorder_.last().draw_calls,
                                                     recorder_.last().triangles, recorder_.last().instances,
                                                     view_.environment().night, view_.environment().wetness,
                                                     renderer_.shadow_size(), view_.environment().snow_cover});
  if (std::string notice = drops_.notice(); !notice.empty()) fi.overlay_lines.insert(fi.overlay_lines.begin(), notice);
  fi.panel = panel;

  renderer_.render(fi);
  const std::string gl_error = gl::error_string();
  if (!gl_error.empty()) {
    std::fprintf(stderr, "meadow-view: error: %s in frame %d\n", gl_error.c_str(), recorder_.counted());
    return false;
  }
  if (!platform_.headless()) {
    platform_.drawable_size(w, h);
    renderer_.blit_to_default(w, h);
  }
  return true;
}

int FrameLoop::finish() {
  stop::loop_ended();
  if (stop::signalled()) {
    std::fprintf(stderr, "meadow-view: stopped by %s after %d frames\n", stop::reason(), recorder_.counted());
  }
  if (st_.headless && recorder_.frames_drawn() == 0) {
    // Stopped (SIGINT, SIGTERM) before the scene was in: there is no picture to write.
    std::fprintf(stderr, "%s: error: stopped before the scene had loaded; nothing was drawn\n",
                 session_.scene_file().c_str());
    return kFailed;
  }
  recorder_.set_storm(thunder_.json());
  if (!recorder_.write_outputs(renderer_, view_.camera())) return kFailed;
  return session_.packs().failed() && st_.headless ? kFailed : kOk;
}

// The viewer; run_viewer() tells stop.h once it has returned.
int run(const ViewerSettings& st) {
  const auto start = Clock::now();
  // A source (a model, or a scene description) is cooked into the viewer's cache first.
  const fs::path cache_root = default_cache_root();
  const std::optional<fs::path> scene = cooked_scene(st.scene, cache_root);
  if (!scene) return kFailed;

  std::string error;
  auto platform = Platform::create({st.headless, st.width, st.height, st.vsync}, error);
  if (!platform) {
    std::fprintf(stderr, "meadow-view: error: %s\n", error.c_str());
    return kNoContext;
  }
  int fw = st.width, fh = st.height;
  platform->drawable_size(fw, fh);
  Renderer renderer;
  if (!renderer.init(fw, fh, {st.msaa, st.seed, st.shadow_size, st.reflections, st.lamp_shadows, st.smoke, st.thinning}, error)) {
    std::fprintf(stderr, "meadow-view: error: %s\n", error.c_str());
    return kFailed;
  }
  renderer.set_measure(!st.stats.empty());
  if (!st.capture_dir.empty()) fs::create_directories(st.capture_dir);
  // The panel (F1) in a window only: headless frames stay as they were.
  const std::unique_ptr<Panel> panel = Panel::create(*platform);
  FrameLoop loop(st, *platform, renderer, panel.get(), *scene, cache_root, start);

  // SIGINT and SIGTERM end the frame loop between frames, so a headless run still writes its
  // screenshot and stats; within a frame that runs long, stop.h's watchdog ends the process.
  // A window is closed through its events, which a software rasterizer's long frame would leave
  // unread: the renderer lets them in each time it waits for what it has drawn so far.
  stop::install();
  if (!platform->headless())
    renderer.set_on_settle([&platform] {
      platform->pump();
      if (platform->should_close()) stop::request_window_close();
    });
  return loop.run();
}

}  // namespace

int run_viewer(const ViewerSettings& st) {
  const int code = run(st);
  stop::finished(code);
  return code;
}

}  // namespace meadow::view
