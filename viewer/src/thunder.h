// The storm's flashes and their thunder as the run meets them: each flash when the storm's
// clock passes its strike (runtime/storm.h), each clap distance / 343 m/s later. Both are
// logged for --stats ("storm": {"flashes", "thunder"}: time on the viewer's clock, distance,
// and for thunder its delay and its flash's place in the list: a near strike's clap can come
// before a far one's); the claps are heard where the viewer has audio (audio.h). Times are the
// weather's: it is moved on before a frame is drawn, so it runs one step ahead of the frame's
// own --time, and a flash logged at t first shows in the frame drawn less than a step before t.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "audio.h"
#include "runtime/frame_state.h"

namespace meadow::view {

class ThunderLog {
 public:
  // `audible`: play the claps (a window; headless runs are silent).
  explicit ThunderLog(bool audible) : audible_(audible) {}

  // After a counted frame whose world is `env`, drawn at `now` on the viewer's clock.
  void update(const Environment& env, float now);
  const nlohmann::ordered_json& json() const { return json_; }

 private:
  struct Clap {
    float time, distance, flash_time;
    uint32_t seed;
    size_t flash;  // its flash's place in json_["flashes"]
  };
  bool audible_;
  int logged_ = -1;  // the last strike of this storm logged
  std::vector<Clap> coming_;
  nlohmann::ordered_json json_ = {{"flashes", nlohmann::ordered_json::array()}, {"thunder", nlohmann::ordered_json::array()}};
  ThunderAudio audio_;
};

}  // namespace meadow::view
