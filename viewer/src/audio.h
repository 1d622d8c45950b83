// Thunder heard (T's storms): each clap synthesised at run time from seeded noise (no sound
// files), rumbling longer and duller the farther its bolt, played through OpenAL Soft on the
// default audio device. Opened on the first clap; without a device the viewer stays silent and
// says so once. Headless runs never open one (thunder is in --stats there: thunder.h).
#pragma once

#include <cstdint>
#include <vector>

namespace meadow::view {

// A clap's samples: mono, kThunderRate per second, -1..1, for a bolt `distance` metres off.
inline constexpr int kThunderRate = 22050;
std::vector<float> thunder_samples(float distance, uint32_t seed);

class ThunderAudio {
 public:
  ThunderAudio() = default;
  ~ThunderAudio();
  ThunderAudio(const ThunderAudio&) = delete;
  ThunderAudio& operator=(const ThunderAudio&) = delete;

  // Plays a clap now (opening the device the first time); silent without one.
  void play(float distance, uint32_t seed);

 private:
  bool open();
  void reap();  // frees the sources (and buffers) that have finished
  bool tried_ = false;
  void* device_ = nullptr;   // ALCdevice
  void* context_ = nullptr;  // ALCcontext
  struct Voice {
    unsigned source = 0, buffer = 0;
  };
  std::vector<Voice> voices_;
};

}  // namespace meadow::view
