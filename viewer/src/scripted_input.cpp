#include "scripted_input.h"

namespace meadow::view {

// Headless runs advance a fixed 1/60 s per frame unless told otherwise; windows use real time.
ScriptedInput::ScriptedInput(const ViewerSettings& st)
    : presses_(st.presses),
      held_(st.held),
      views_(st.views),
      use_fixed_dt_(st.fixed_dt.has_value() || st.headless),
      fixed_step_(st.fixed_dt.value_or(1.0f / 60.0f)),
      frame_limit_(st.frames ? *st.frames : !st.views.empty() ? int(st.views.size()) : (st.headless ? 1 : 0)) {}

std::optional<Key> ScriptedInput::next_press() {
  if (next_press_ >= presses_.size()) return std::nullopt;
  return presses_[next_press_++];
}

void ScriptedInput::hold(InputState& input) const {
  for (Key k : held_) input.held[int(k)] = true;
}

const std::pair<glm::vec3, glm::vec3>* ScriptedInput::view(int counted) const {
  return counted >= 0 && size_t(counted) < views_.size() ? &views_[size_t(counted)] : nullptr;
}

}  // namespace meadow::view
