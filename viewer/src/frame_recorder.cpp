#include "frame_recorder.h"

#include <glad/gl.h>
#include <sys/resource.h>

#include <cstdio>
#include <string>

#include "png_file.h"

namespace meadow::view {

FrameRecorder::FrameRecorder(const ViewerSettings& st, Clock::time_point start)
    : capture_dir_(st.capture_dir), screenshot_(st.screenshot), stats_(st.stats), start_(start) {
  log_.keep_frames = !st.stats.empty();
}

double FrameRecorder::ms_since(Clock::time_point t) const {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

void FrameRecorder::drawn(bool scene_shown, bool loaded) {
  ++log_.drawn;
  if (scene_shown && log_.first_frame_ms < 0) {
    glFinish();
    log_.first_frame_ms = ms_since(start_);
  }
  if (loaded && log_.loaded_ms < 0) log_.loaded_ms = ms_since(start_);
}

bool FrameRecorder::record(const Renderer& renderer, bool last, Clock::time_point frame_start) {
  if (!capture_dir_.empty() || (!screenshot_.empty() && last)) {
    pixels_ = renderer.read_pixels();
    if (!capture_dir_.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", counted_);
      if (!write_png(capture_dir_ / name, renderer.width(), renderer.height(), pixels_)) {
        std::fprintf(stderr, "%s: error: cannot write frame\n", (capture_dir_ / name).c_str());
        return false;
      }
    }
  }
  log_.record(ms_since(frame_start), renderer.stats());
  ++counted_;
  return true;
}

bool FrameRecorder::write_outputs(const Renderer& renderer, const Camera& camera) {
  if (!screenshot_.empty()) {
    if (pixels_.empty()) pixels_ = renderer.read_pixels();
    if (!write_png(screenshot_, renderer.width(), renderer.height(), pixels_)) {
      std::fprintf(stderr, "%s: error: cannot write the screenshot\n", screenshot_.c_str());
      return false;
    }
  }
  if (stats_.empty()) return true;
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  const StatsContext context{.renderer = renderer.gl_renderer(),
                             .width = renderer.width(),
                             .height = renderer.height(),
                             .samples = renderer.samples(),
                             .bytes_uploaded = renderer.bytes_uploaded(),
                             .peak_rss_bytes = uint64_t(ru.ru_maxrss) * 1024,
                             .camera_position = camera.position(),
                             .camera_target = camera.position() + camera.front()};
  // A scene's path or a pack's name may hold bytes that are not UTF-8: written as U+FFFD.
  const std::string text = log_.json(context).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  if (!write_whole(stats_, {reinterpret_cast<const uint8_t*>(text.data()), text.size()})) {
    std::fprintf(stderr, "%s: error: cannot write stats\n", stats_.c_str());
    return false;
  }
  return true;
}

}  // namespace meadow::view
