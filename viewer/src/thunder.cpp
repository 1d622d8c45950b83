#include "thunder.h"

#include <algorithm>

namespace meadow::view {

void ThunderLog::update(const Environment& env, float now) {
  if (env.storm_clock <= 0.0f) {
    logged_ = -1;  // the next storm strikes anew; claps already coming still roll in
  } else if (const std::optional<Strike> last = last_strike(env.seed, env.storm_clock)) {
    for (int i = logged_ + 1; i <= last->index; ++i) {
      const Strike s = strike(env.seed, i);
      // When it flashed on the viewer's clock: the frame's time less how long ago it struck.
      const float at = now - (env.storm_clock - s.time);
      json_["flashes"].push_back({{"time", at}, {"distance", s.distance}, {"azimuth", s.azimuth}});
      coming_.push_back({at + s.distance / kSpeedOfSound, s.distance, at, s.bolt_seed, json_["flashes"].size() - 1});
    }
    logged_ = last->index;
  }
  std::sort(coming_.begin(), coming_.end(), [](const Clap& a, const Clap& b) { return a.time < b.time; });
  while (!coming_.empty() && coming_.front().time <= now) {
    const Clap c = coming_.front();
    coming_.erase(coming_.begin());
    json_["thunder"].push_back(
        {{"time", c.time}, {"distance", c.distance}, {"delay", c.time - c.flash_time}, {"flash", c.flash}});
    if (audible_) audio_.play(c.distance, c.seed);
  }
}

}  // namespace meadow::view
