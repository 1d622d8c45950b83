#include "viewer.h"

#include <glad/gl.h>
#include <png.h>
#include <sys/resource.h>

#include <algorithm>
#include <csetjmp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <memory>
#include <thread>
#include <atomic>
#include <optional>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>

#include "loader.h"
#include "meadow/pack/writer.h"
#include "meadow/version.h"
#include "platform.h"
#include "renderer.h"
#include "runtime/sources.h"
#include "stop.h"

namespace fs = std::filesystem;

namespace meadow::view {

namespace {

constexpr int kOk = 0, kFailed = 1, kNoContext = 3;  // 2, usage, is main()'s


double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5))];
}

// Written whole or not at all (pack::write_file_atomic: a temporary file beside it, renamed
// over it), so a viewer ended in the middle (stop.h's watchdog, a kill) leaves the old file or
// none; the watchdog removes the temporary one.
bool write_whole(const fs::path& path, std::span<const uint8_t> bytes) {
  return pack::write_file_atomic(path, bytes, {.sync = false, .on_temporary = stop::writing}).ok();
}

// libpng at zlib's fastest level with the Sub filter: a 960x540 frame in about 25 ms and
// 730 kB (stb_image_write took 175 ms for 910 kB, as long as drawing a frame on llvmpipe).
bool png_encode(int w, int h, const std::vector<uint8_t>& rgba, std::vector<uint8_t>& encoded) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  bool ok = png && info;
  if (!ok) {
    // nothing encoded
  } else if (setjmp(png_jmpbuf(png))) {  // libpng reports an error by a longjmp to here
    ok = false;
  } else {
    png_set_write_fn(
        png, &encoded,
        [](png_structp p, png_bytep data, png_size_t n) {
          auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(p));
          out->insert(out->end(), data, data + n);
        },
        nullptr);
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; ++y) png_write_row(png, rgba.data() + size_t(y) * size_t(w) * 4);
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  return ok;
}

// Encoded in memory, then written whole.
bool write_png(const fs::path& path, int w, int h, const std::vector<uint8_t>& rgba) {
  std::vector<uint8_t> encoded;
  return png_encode(w, h, rgba, encoded) && write_whole(path, encoded);
}

// The packs of the open scene: requested, loaded, and watched on disk. A scene pack pulls in
// the packs it names; a pack the cooker replaces is loaded again (the cooker replaces packs
// atomically, so a changed file is a whole new pack). Watching and loading run on the loader's
// thread, so a replaced pack is read while the render thread is still drawing a frame.
class ScenePacks {
 public:
  explicit ScenePacks(fs::path scene_file) : dir_(scene_file.parent_path()) { request(scene_file.filename().string()); }

  // Hands finished loads to the renderer, at most `max_packs` of them, calling `on_scene`
  // first for a scene pack. A pack that could not be loaded is reported and not retried until
  // its file changes (one that loaded before stays as it was); one whose content is what the
  // renderer already has is dropped.
  template <class OnScene>
  void poll(Renderer& renderer, OnScene&& on_scene, size_t max_packs = std::numeric_limits<size_t>::max()) {
    for (size_t handed = 0; handed < max_packs;) {
      auto r = loader_.poll();
      if (!r) break;
      const std::string name = r->path.filename().string();
      std::erase(pending_, name);  // so that a corrected pack is requested again
      if (!r->pack) {
        if (hashes_.count(name)) {
          // A pack that went bad under us (cut short, or being copied over): the renderer keeps
          // the whole one it has, and the loader reads the file again when it changes.
          std::fprintf(stderr, "%s: error: %s; keeping the pack loaded before until the file is whole again\n",
                       r->path.c_str(), r->error.c_str());
        } else {
          std::fprintf(stderr, "%s: error: %s\n", r->path.c_str(), r->error.c_str());
          failed_ = true;
        }
        std::fflush(stderr);
        continue;
      }
      const uint64_t hash = r->pack->pack.header().content_hash;
      auto known = hashes_.find(name);
      if (known != hashes_.end() && known->second == hash) continue;  // e.g. asked for twice
      if (known != hashes_.end()) reloaded_.push_back(name);
      hashes_[name] = hash;
      const pack::Pack& p = r->pack->pack;
      if (p.kind() == pack::PackKind::Scene) {
        have_scene_ = true;
        on_scene(p);
        // Every named pack that is missing or differs from what is loaded.
        for (const pack::PackRef& ref : p.table<pack::PackRef>()) {
          const std::string file(p.string(ref.file));
          auto it = hashes_.find(file);
          if (it == hashes_.end() || it->second != ref.content_hash) request(file);
        }
      }
      renderer.set_pack(name, std::move(r->pack));
      ++handed;
    }
  }

  // The packs loaded again since the last call: the caller says so once a frame has shown them
  // whole (their uploads done).
  std::vector<std::string> take_reloaded() { return std::exchange(reloaded_, {}); }

  // True once, on the first call after the scene and every pack it names are in.
  bool first_time_whole() {
    if (announced_ || !settled()) return false;
    announced_ = true;
    return true;
  }

  bool have_scene() const { return have_scene_; }
  // A pack could not be loaded and there is no earlier version of it to show.
  bool failed() const { return failed_; }
  bool busy() const { return loader_.busy(); }
  // Blocks until a requested pack has been read (or `timeout` has passed).
  void wait(std::chrono::milliseconds timeout) const { loader_.wait(timeout); }
  // The scene and every pack it names have arrived (their textures may still be uploading).
  bool settled() const { return have_scene_ && pending_.empty() && !loader_.busy(); }

 private:
  void request(const std::string& name) {  // queues a pack of the scene's folder once
    if (std::find(pending_.begin(), pending_.end(), name) != pending_.end()) return;
    pending_.push_back(name);
    loader_.request(dir_ / name);
  }

  fs::path dir_;
  Loader loader_;
  std::map<std::string, uint64_t> hashes_;   // loaded pack file -> content hash
  std::vector<std::string> pending_;         // requested, not arrived yet
  std::vector<std::string> reloaded_;
  bool have_scene_ = false, failed_ = false, announced_ = false;
};

// Figures of the counted frames, for --stats and the overlay.
struct StatsLog {
  std::vector<double> cpu_ms;
  std::vector<std::string> pass_names;  // every pass that ran in a counted frame, first seen first
  std::map<std::string, std::vector<double>> pass_gpu_ms, pass_cpu_ms, pass_fragments;
  uint64_t max_draws = 0, max_tris = 0, max_frags = 0, max_shaded = 0;
  FrameStats last;
  bool keep_frames = false;  // per_frame: only for --stats (a window counts every frame)
  nlohmann::ordered_json per_frame = nlohmann::ordered_json::array();  // each counted frame's figures
  double first_frame_ms = -1, loaded_ms = -1;
  uint64_t drawn = 0;  // every frame rendered, counted or not (a window draws while loading)

  void record(double frame_cpu_ms, const FrameStats& s) {
    last = s;
    cpu_ms.push_back(frame_cpu_ms);
    for (const PassStats& p : s.passes) {
      if (!pass_gpu_ms.count(p.name)) pass_names.push_back(p.name);
      pass_gpu_ms[p.name].push_back(p.gpu_ms);
      pass_cpu_ms[p.name].push_back(p.cpu_ms);
      pass_fragments[p.name].push_back(double(p.fs_invocations));
    }
    max_draws = std::max(max_draws, s.draw_calls);
    max_tris = std::max(max_tris, s.triangles);
    max_frags = std::max(max_frags, s.fs_invocations);
    max_shaded = std::max(max_shaded, s.fragments_shaded);
    if (!keep_frames) return;
    nlohmann::ordered_json gpu = nlohmann::ordered_json::object(), fills = nlohmann::ordered_json::object();
    for (const PassStats& p : s.passes) {
      gpu[p.name] = p.gpu_ms;
      fills[p.name] = p.fs_invocations;
    }
    per_frame.push_back({{"cpu_ms", frame_cpu_ms},
                         {"fragments_shaded", s.fragments_shaded},
                         {"invocations", s.fs_invocations},
                         {"gpu_ms", std::move(gpu)},
                         {"pass_invocations", std::move(fills)}});
  }

  bool write(const fs::path& path, const Renderer& renderer, const Camera& camera) const {
    struct rusage ru {};
    getrusage(RUSAGE_SELF, &ru);
    nlohmann::ordered_json j;
    j["renderer"] = renderer.gl_renderer();
    j["size"] = {renderer.width(), renderer.height()};
    j["samples"] = renderer.samples();
    j["frames"] = cpu_ms.size();
    j["frames_drawn"] = drawn;
    j["time_to_first_frame_ms"] = first_frame_ms;
    j["time_to_fully_loaded_ms"] = loaded_ms;
    j["cpu_frame_ms"] = {{"median", percentile(cpu_ms, 0.5)}, {"p95", percentile(cpu_ms, 0.95)}, {"max", percentile(cpu_ms, 1.0)}};
    // Per pass, medians over the frames it ran in: GPU time, and the CPU time spent issuing it.
    // Fragment shader invocations, the driver's count (0 where it has no pipeline statistics):
    // a pass's fill, which unlike its time does not depend on what else the machine is doing.
    nlohmann::ordered_json gpu = nlohmann::ordered_json::object(), cpu = nlohmann::ordered_json::object(),
                           frags = nlohmann::ordered_json::object();
    for (const std::string& name : pass_names) {
      gpu[name] = percentile(pass_gpu_ms.at(name), 0.5);
      cpu[name] = percentile(pass_cpu_ms.at(name), 0.5);
      frags[name] = uint64_t(percentile(pass_fragments.at(name), 0.5));
    }
    j["gpu_ms"] = gpu;
    j["pass_cpu_ms"] = cpu;
    j["pass_fragments"] = frags;
    j["draw_calls"] = {{"last", last.draw_calls}, {"max", max_draws}};
    nlohmann::ordered_json per_pass = nlohmann::ordered_json::object();
    for (const PassStats& p : last.passes) per_pass[p.name] = p.draw_calls;
    j["pass_draw_calls"] = per_pass;  // the last frame's, by pass
    j["triangles"] = {{"last", last.triangles}, {"max", max_tris}};
    j["instances_drawn"] = last.instances;
    j["instance_lods"] = last.instance_lods;  // the last frame's instances by LOD (0 = full detail)
    j["culled"] = last.culled;
    const double pixels_in_frame = double(renderer.width()) * double(renderer.height());
    // Shaded: the lighting and sky shaders' own count (what the budget is about). Invocations:
    // the pipeline statistic, prepass included, as the driver counts it (see FrameStats).
    j["fragments"] = {
        {"shaded", {{"last", last.fragments_shaded}, {"max", max_shaded},
                    {"per_pixel", double(last.fragments_shaded) / pixels_in_frame}}},
        {"invocations", {{"last", last.fs_invocations}, {"max", max_frags},
                         {"prepass", last.fs_invocations_prepass},
                         {"per_pixel", double(last.fs_invocations) / pixels_in_frame}}}};
    j["bytes_uploaded"] = renderer.bytes_uploaded();
    j["peak_rss_bytes"] = uint64_t(ru.ru_maxrss) * 1024;
    // Where the camera ended, as C prints it and --camera takes it.
    const glm::vec3 p = camera.position(), t = camera.position() + camera.front();
    j["camera"] = {{"position", {p.x, p.y, p.z}}, {"target", {t.x, t.y, t.z}}};
    // Each counted frame (with --views, one a view): its time, fragments and fills by pass.
    j["per_frame"] = per_frame;
    const std::string text = j.dump(2) + "\n";
    return write_whole(path, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
  }
};

}  // namespace

namespace {

// Runs meadow-cook on a source into its cache folder, passing on what the cooker printed
// (its messages name the file and line). False when the cook failed.
bool cook_source(const OpenTarget& t) {
  std::error_code ec;
  fs::create_directories(t.packs, ec);
  const CookRun r = run_cooker(find_cooker(), t.path, t.packs);
  if (!r.output.empty()) std::fputs(r.output.c_str(), stderr);
  if (r.exit_code != 0) {
    std::fprintf(stderr, "meadow-view: error: cannot cook %s (%s)\n", t.path.c_str(),
                 r.exit_code < 0 ? "meadow-cook did not start" : ("meadow-cook exit " + std::to_string(r.exit_code)).c_str());
    return false;
  }
  return true;
}

// The viewer; run_viewer() tells stop.h once it has returned.
int run(const ViewerSettings& st);

}  // namespace

int run_viewer(const ViewerSettings& st) {
  const int code = run(st);
  stop::finished(code);
  return code;
}

namespace {

int run(const ViewerSettings& st) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  auto ms_since = [&](Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); };
  // A source (a model, or a scene description) is cooked into the viewer's cache first.
  fs::path scene_dir = st.scene;
  const fs::path cache_root = default_cache_root();
  if (auto target = open_target(st.scene, cache_root); target && target->cook) {
    if (!cook_source(*target)) return kFailed;
    scene_dir = target->packs;
  }
  auto scene_file_of = [](const fs::path& d) { return d.extension() == ".mpk" ? d : d / "scene.mpk"; };
  fs::path scene_file = scene_file_of(scene_dir);

  std::string error;
  auto platform = Platform::create({st.headless, st.width, st.height, st.vsync}, error);
  if (!platform) {
    std::fprintf(stderr, "meadow-view: error: %s\n", error.c_str());
    return kNoContext;
  }
  int fw = st.width, fh = st.height;
  platform->drawable_size(fw, fh);
  Renderer renderer;
  if (!renderer.init(fw, fh, {st.msaa, st.seed, st.shadow_size}, error)) {
    std::fprintf(stderr, "meadow-view: error: %s\n", error.c_str());
    return kFailed;
  }
  renderer.set_measure(!st.stats.empty());
  if (!st.capture_dir.empty()) fs::create_directories(st.capture_dir);

  auto scene_packs = std::make_unique<ScenePacks>(scene_file);
  ScenePacks* packs_ptr = scene_packs.get();
  // A file dropped on the window: cooked on a thread of its own while the scene stays live.
  // The thread is detached, so closing the viewer never waits for a cook.
  struct DroppedCook {
    OpenTarget target;
    std::atomic<bool> done{false};
    bool ok = false;
  };
  std::shared_ptr<DroppedCook> dropped_cook;
  std::string notice;  // shown on the overlay for a few seconds (a cook's failure)
  Clock::time_point notice_until{};
  pack::SceneSettings settings{};
  bool have_settings = false;
  SceneLook look;
  Camera camera(glm::vec3(27, 8, -3.5f), glm::vec3(0, 2, 0));
  bool camera_set = false;
  if (st.camera) {
    camera.look_at(st.camera->first, st.camera->second);
    camera_set = true;
  }
  ViewState state;
  Environment env;
  MotionSettings motion;
  TourPlayer tour;
  InputState input;
  // Where the free-flight camera may go: the scene pack's bounds, the static pack's ground
  // (taken again whenever the static pack the renderer holds changes: a reload, another scene).
  CameraLimits limits;
  uint64_t ground_of = 0;  // content hash of the static pack `limits.ground` came from; 0: none
  float sim_time = st.start_time;
  // Headless runs advance a fixed 1/60 s per frame unless told otherwise; windows use real time.
  const bool use_fixed_dt = st.fixed_dt.has_value() || st.headless;
  const float fixed_step = st.fixed_dt.value_or(1.0f / 60.0f);
  const int frame_limit = st.frames ? *st.frames : !st.views.empty() ? int(st.views.size()) : (st.headless ? 1 : 0);
  StatsLog log;
  log.keep_frames = !st.stats.empty();
  int counted = 0;
  size_t press_index = 0;
  std::vector<uint8_t> pixels;

  // A new scene pack: its tour, settings and look. A reload keeps the camera and the toggles.
  auto on_scene = [&](const pack::Pack& p) {
    const auto samples = p.table<pack::TourSample>();
    tour = TourPlayer(std::vector<pack::TourSample>(samples.begin(), samples.end()));
    state.touring = false;
    look = scene_look(p);
    limits.set_bounds(p.single<pack::CameraBounds>());
    const pack::SceneSettings* set = p.single<pack::SceneSettings>();
    if (!set) return;
    settings = *set;
    have_settings = true;
    if (settings.move_speed > 0) motion.move_speed = settings.move_speed;
    if (!camera_set) {
      camera.look_at(glm::make_vec3(settings.camera_position), glm::make_vec3(settings.camera_target));
      camera_set = true;
    }
    state.fog_density = settings.fog_density;
    state.fog_step = settings.fog_density_step;
    if (counted == 0 && log.first_frame_ms < 0) {
      state.fog = settings.fog_enabled;
      state.rain = settings.rain_enabled;
      state.night = settings.start_at_night;
      env.snap(state);
    }
  };
  // Another scene replaces this one: its packs, camera and settings (the toggles stay).
  std::optional<fs::path> open_next;
  auto open_scene = [&](const fs::path& dir) {
    renderer.clear_packs();
    scene_file = scene_file_of(dir);
    scene_packs = std::make_unique<ScenePacks>(scene_file);
    packs_ptr = scene_packs.get();
    camera_set = st.camera.has_value();
    have_settings = false;
    state.touring = false;  // the old scene's tour and look end with it
    tour = TourPlayer();
    look = SceneLook{};
    motion = MotionSettings{};
    limits = CameraLimits{};
    ground_of = 0;
    std::printf("meadow-view: opened %s\n", scene_file.c_str());
    std::fflush(stdout);
  };
  auto handle_key = [&](Key k) {
    const bool was_captured = state.mouse_captured;
    KeyResult r = press_key(k, state, camera);
    if (!r.message.empty()) {
      std::printf("%s\n", r.message.c_str());
      std::fflush(stdout);
    }
    if (state.mouse_captured != was_captured) platform->set_mouse_capture(state.mouse_captured);
    if (r.tour_toggled && state.touring) {
      if (tour.empty()) {
        std::fprintf(stderr, "meadow-view: the scene has no tour\n");
        state.touring = false;
      } else {
        tour.start();
      }
    }
  };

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
  auto last_frame = Clock::now();
  while (!state.quit && !platform->should_close() && !stop::requested()) {
    const auto frame_start = Clock::now();
    const float real_dt = std::chrono::duration<float>(frame_start - last_frame).count();
    last_frame = frame_start;
    const float dt = use_fixed_dt ? fixed_step : std::min(real_dt, 0.1f);

    // In a window, one pack joins the scene a frame: the scene pack (sky, camera) shows at
    // once, and each other pack's uploads and first draw (which a software rasterizer
    // spends compiling shader variants on) get a frame of their own.
    if (open_next) {  // between frames, so that no reference to the old scene's packs is live
      open_scene(*open_next);
      open_next.reset();
    }
    ScenePacks& packs = *packs_ptr;
    packs.poll(renderer, on_scene, st.headless ? std::numeric_limits<size_t>::max() : 1);
    if (st.headless) {
      // Headless, a frame is drawn only once everything it shows is in: frames drawn while
      // packs stream in would be thrown away, and each costs as much as a counted one.
      renderer.upload(std::numeric_limits<uint64_t>::max());
      if (!packs.settled() || renderer.uploads_pending()) {
        if (packs.failed()) return kFailed;
        // Nothing loadable: give up rather than wait forever.
        if (!packs.have_scene() && !packs.busy() && ms_since(t_start) > 30000) {
          std::fprintf(stderr, "%s: error: no scene pack arrived\n", scene_file.c_str());
          return kFailed;
        }
        packs.wait(std::chrono::milliseconds(100));
        last_frame = Clock::now();
        continue;
      }
    }

    // Input: the platform's keys, then one scripted key per counted frame.
    platform->poll(input, handle_key);
    if (auto target = dropped_target(platform->take_dropped(), cache_root)) {
      if (!target->cook) {
        open_next = target->packs;
      } else if (!dropped_cook) {
        std::fprintf(stderr, "meadow-view: cooking %s\n", target->path.c_str());
        dropped_cook = std::make_shared<DroppedCook>();
        dropped_cook->target = *target;
        std::thread([job = dropped_cook] {
          job->ok = cook_source(job->target);
          job->done.store(true, std::memory_order_release);
        }).detach();
      } else {
        notice = "still cooking " + dropped_cook->target.path.filename().string() + "; drop again when it is open";
        notice_until = Clock::now() + std::chrono::seconds(4);
      }
    }
    if (dropped_cook && dropped_cook->done.load(std::memory_order_acquire)) {
      if (dropped_cook->ok) {
        open_next = dropped_cook->target.packs;
      } else {
        notice = "cannot cook " + dropped_cook->target.path.filename().string() + " (see the terminal); kept the scene";
        notice_until = Clock::now() + std::chrono::seconds(6);
      }
      dropped_cook.reset();
    }
    const bool loaded = packs.settled() && !renderer.uploads_pending();
    const bool counting = loaded || !st.headless;
    if (counting && press_index < st.presses.size()) handle_key(st.presses[press_index++]);
    if (counting)
      for (Key k : st.held) input.held[int(k)] = true;

    const pack::Pack* static_pack = renderer.pack_of("static.mpk");
    if (const uint64_t h = static_pack ? static_pack->header().content_hash : 0; h != ground_of) {
      limits.ground = static_pack ? Heightfield::of(*static_pack) : Heightfield();
      ground_of = h;
    }
    // Camera: --views' camera for this frame, then the tour (its baked path, as it is), or the
    // user's free flight, kept in the world.
    if (counting && size_t(counted) < st.views.size()) camera.look_at(st.views[size_t(counted)].first, st.views[size_t(counted)].second);
    if (state.touring) {
      if (!tour.advance(dt)) state.touring = false;
      camera.look_at(tour.position(), tour.target());
    } else {
      apply_motion(input, state, motion, dt, camera);
      camera.set_position(clamp_to_limits(camera.position(), limits));
    }
    if (counting) env.step(state, dt);

    renderer.upload(16ull << 20);
    int w = fw, h = fh;
    platform->drawable_size(w, h);
    if ((w != renderer.width() || h != renderer.height()) && w > 0 && h > 0) renderer.resize(w, h);

    FrameInput fi;
    const float aspect = float(renderer.width()) / float(std::max(renderer.height(), 1));
    const float fov = glm::radians(have_settings ? settings.fov_y_degrees : 60.0f);
    fi.view = camera.view();
    fi.near_plane = have_settings ? settings.near_plane : 0.1f;
    fi.proj = camera_projection(fov, aspect, fi.near_plane, have_settings ? settings.far_plane : 3000.0f);
    fi.camera_position = camera.position();
    fi.fov_y_radians = fov;
    fi.shadow_view = state.shadow_view;
    fi.pixel_angle = fov / float(std::max(renderer.height(), 1));
    fi.time = sim_time;
    fi.mode = state.mode;
    fi.world = frame_state(look, env, state);
    if (const pack::Pack* b = renderer.pack_of("balloon.mpk")) fi.balloon_transform = balloon_transform(*b, sim_time);
    if (state.overlay)
      fi.overlay_lines = overlay_lines(state, {log.cpu_ms.empty() ? 0.0 : log.cpu_ms.back(), log.last.draw_calls,
                                               log.last.triangles, log.last.instances, env.night, env.wetness,
                                               renderer.shadow_size()});
    if (!notice.empty() && Clock::now() < notice_until) fi.overlay_lines.insert(fi.overlay_lines.begin(), notice);

    renderer.render(fi);
    ++log.drawn;
    const std::string gl_error = gl::error_string();
    if (!gl_error.empty()) {
      std::fprintf(stderr, "meadow-view: error: %s in frame %d\n", gl_error.c_str(), counted);
      return kFailed;
    }
    if (!platform->headless()) {
      platform->drawable_size(w, h);
      renderer.blit_to_default(w, h);
    }
    if (packs.have_scene() && log.first_frame_ms < 0) {
      glFinish();
      log.first_frame_ms = ms_since(t_start);
    }
    if (loaded && log.loaded_ms < 0) log.loaded_ms = ms_since(t_start);

    if (counting) {
      if (!st.capture_dir.empty() || (!st.screenshot.empty() && frame_limit > 0 && counted + 1 == frame_limit)) {
        pixels = renderer.read_pixels();
        if (!st.capture_dir.empty()) {
          char name[32];
          std::snprintf(name, sizeof name, "frame_%05d.png", counted);
          if (!write_png(st.capture_dir / name, renderer.width(), renderer.height(), pixels)) {
            std::fprintf(stderr, "%s: error: cannot write frame\n", (st.capture_dir / name).c_str());
            return kFailed;
          }
        }
      }
      log.record(ms_since(frame_start), renderer.stats());
      ++counted;
      sim_time += dt;
    }
    platform->present();
    if (!renderer.uploads_pending() && packs.first_time_whole()) {
      std::printf("meadow-view: loaded %s\n", scene_file.parent_path().c_str());  // a finished frame shows it all
      std::fflush(stdout);
    }
    if (auto reloaded = renderer.uploads_pending() ? std::vector<std::string>{} : packs.take_reloaded(); !reloaded.empty()) {
      glFinish();  // "reloaded" once a finished frame shows it (a test, or a person, may time it)
      for (const std::string& name : reloaded) std::printf("meadow-view: reloaded %s\n", name.c_str());
      std::fflush(stdout);
    }
    if (st.headless && packs.failed()) return kFailed;
    if (frame_limit > 0 && counted >= frame_limit) break;
  }

  stop::loop_ended();
  if (stop::signalled()) {
    std::fprintf(stderr, "meadow-view: stopped by %s after %d frames\n", stop::reason(), counted);
  }
  if (st.headless && log.drawn == 0) {
    // Stopped (SIGINT, SIGTERM) before the scene was in: there is no picture to write.
    std::fprintf(stderr, "%s: error: stopped before the scene had loaded; nothing was drawn\n", scene_file.c_str());
    return kFailed;
  }
  if (!st.screenshot.empty()) {
    if (pixels.empty()) pixels = renderer.read_pixels();
    if (!write_png(st.screenshot, renderer.width(), renderer.height(), pixels)) {
      std::fprintf(stderr, "%s: error: cannot write the screenshot\n", st.screenshot.c_str());
      return kFailed;
    }
  }
  if (!st.stats.empty() && !log.write(st.stats, renderer, camera)) {
    std::fprintf(stderr, "%s: error: cannot write stats\n", st.stats.c_str());
    return kFailed;
  }
  return packs_ptr->failed() && st.headless ? kFailed : kOk;
}

}  // namespace

}  // namespace meadow::view
