#include "audio.h"

#include <AL/al.h>
#include <AL/alc.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meadow::view {

namespace {
// A 32-bit xorshift: the noise of one clap, the same for its seed.
struct Noise {
  uint32_t state;
  float next() {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return float(state) / 2147483648.0f - 1.0f;
  }
};
}  // namespace

std::vector<float> thunder_samples(float distance, uint32_t seed) {
  Noise n{seed | 1u};
  const float near = 1.0f / (1.0f + distance / 600.0f);  // 1 overhead .. about 0.2 at 2.5 km
  const float seconds = std::min(3.0f + distance / 800.0f, 7.0f);
  std::vector<float> out(size_t(seconds * float(kThunderRate)));
  // The rumble rolls: a few swells at random times in the first two seconds, the nearer the
  // bolt the sooner, each a smooth bump over the decay.
  float rolls[5][2];
  for (auto& r : rolls) {
    r[0] = (0.5f + 0.5f * n.next()) * (2.0f - near);
    r[1] = 0.5f + 0.5f * (0.5f + 0.5f * n.next());
  }
  // Low-passed noise: a far clap loses its crack and keeps its rumble.
  const float cut = 0.02f + 0.25f * near * near;
  float low = 0, lower = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const float t = float(i) / float(kThunderRate);
    const float white = n.next();
    low += cut * (white - low);
    lower += 0.02f * (low - lower);
    float swell = std::exp(-t / (0.8f + 1.5f * (1.0f - near)));
    for (const auto& r : rolls) swell += r[1] * std::exp(-(t - r[0]) * (t - r[0]) / 0.08f);
    const float crack = near > 0.5f && t < 0.15f ? white * (1.0f - t / 0.15f) * (near - 0.5f) * 2.0f : 0.0f;
    const float fade = std::min(1.0f, (seconds - t) / 0.5f);
    out[i] = (lower * 6.0f + low * 1.5f) * swell * fade + crack * 0.6f;
  }
  float peak = 1e-6f;
  for (float s : out) peak = std::max(peak, std::abs(s));
  const float gain = (0.25f + 0.65f * near) / peak;
  for (float& s : out) s *= gain;
  return out;
}

ThunderAudio::~ThunderAudio() {
  for (const Voice& v : voices_) {
    alSourceStop(v.source);
    alDeleteSources(1, &v.source);
    alDeleteBuffers(1, &v.buffer);
  }
  if (context_) {
    alcMakeContextCurrent(nullptr);
    alcDestroyContext(static_cast<ALCcontext*>(context_));
  }
  if (device_) alcCloseDevice(static_cast<ALCdevice*>(device_));
}

bool ThunderAudio::open() {
  if (tried_) return context_ != nullptr;
  tried_ = true;
  ALCdevice* device = alcOpenDevice(nullptr);
  if (!device) {
    std::fprintf(stderr, "meadow-view: no audio device: thunder is silent\n");
    return false;
  }
  ALCcontext* context = alcCreateContext(device, nullptr);
  if (!context || !alcMakeContextCurrent(context)) {
    std::fprintf(stderr, "meadow-view: the audio device would not play: thunder is silent\n");
    if (context) alcDestroyContext(context);
    alcCloseDevice(device);
    return false;
  }
  device_ = device;
  context_ = context;
  return true;
}

void ThunderAudio::reap() {
  std::erase_if(voices_, [](const Voice& v) {
    ALint state = AL_STOPPED;
    alGetSourcei(v.source, AL_SOURCE_STATE, &state);
    if (state == AL_PLAYING) return false;
    alDeleteSources(1, &v.source);
    alDeleteBuffers(1, &v.buffer);
    return true;
  });
}

void ThunderAudio::play(float distance, uint32_t seed) {
  if (!open()) return;
  reap();
  const std::vector<float> samples = thunder_samples(distance, seed);
  std::vector<int16_t> pcm(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) pcm[i] = int16_t(std::clamp(samples[i], -1.0f, 1.0f) * 32000.0f);
  Voice v;
  alGenBuffers(1, &v.buffer);
  alBufferData(v.buffer, AL_FORMAT_MONO16, pcm.data(), ALsizei(pcm.size() * sizeof(int16_t)), kThunderRate);
  alGenSources(1, &v.source);
  alSourcei(v.source, AL_BUFFER, ALint(v.buffer));
  alSourcePlay(v.source);
  if (alGetError() != AL_NO_ERROR) std::fprintf(stderr, "meadow-view: OpenAL could not play a clap of thunder\n");
  voices_.push_back(v);
}

}  // namespace meadow::view
