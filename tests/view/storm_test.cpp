// Thunderstorms without GL: when strikes fall (runtime/storm.h), their flash, their bolt's
// shape, thunder's delay, and T among the weathers.
#include <gtest/gtest.h>

#include "audio.h"
#include "runtime/frame_state.h"
#include "runtime/runtime.h"
#include "runtime/storm.h"

using namespace meadow::view;

TEST(Storm, StrikesFallThreeToTwelveSecondsApartTheSameForASeed) {
  float last = 0;
  for (int i = 0; i < 40; ++i) {
    const Strike s = strike(7, i);
    EXPECT_GE(s.time - last, 3.0f) << i;
    EXPECT_LE(s.time - last, 12.0f) << i;
    EXPECT_GE(s.distance, 250.0f);
    EXPECT_LE(s.distance, 2500.0f);
    EXPECT_NEAR(s.thunder_time() - s.time, s.distance / 343.0f, 1e-4f);
    last = s.time;
    EXPECT_EQ(strike(7, i).bolt_seed, s.bolt_seed) << "the same seed, the same strike";
  }
  EXPECT_NE(strike(7, 0).time, strike(8, 0).time) << "another seed, other strikes";
  EXPECT_FALSE(last_strike(7, strike(7, 0).time - 0.01f)) << "nothing before the first";
  EXPECT_EQ(last_strike(7, strike(7, 3).time + 0.01f)->index, 3);
}

TEST(Storm, AFlashLightsForAFifthOfASecondAndABoltIsJaggedAndReachesTheGround) {
  EXPECT_EQ(flash_brightness(-0.01f), 0.0f);
  EXPECT_GT(flash_brightness(0.0f), 0.9f);
  EXPECT_GT(flash_brightness(0.1f), 0.0f);
  EXPECT_EQ(flash_brightness(kFlashSeconds), 0.0f);
  const glm::vec3 ground(100, 0, -40);
  const auto shape = bolt_shape(42, ground, 650.0f);
  ASSERT_GT(shape.size(), 20u);
  float lowest = 1e9f, highest = -1e9f, spread = 0;
  int branches = 0;
  for (const BoltSegment& s : shape) {
    lowest = std::min(lowest, std::min(s.a.y, s.b.y));
    highest = std::max(highest, std::max(s.a.y, s.b.y));
    spread = std::max(spread, glm::length(glm::vec2(s.b.x - ground.x, s.b.z - ground.z)));
    branches += s.weight < 1.0f;
  }
  EXPECT_FLOAT_EQ(highest, 650.0f) << "from the cloud base";
  EXPECT_FLOAT_EQ(lowest, 0.0f) << "to the ground";
  EXPECT_EQ(shape[size_t(std::find_if(shape.begin(), shape.end(), [](const BoltSegment& s) { return s.b.y == 0.0f; }) - shape.begin())].b, ground);
  EXPECT_GT(spread, 10.0f) << "jagged, not a straight line";
  EXPECT_GT(branches, 0) << "with branches";
  const auto again = bolt_shape(42, ground, 650.0f);
  EXPECT_EQ(again.size(), shape.size());
  EXPECT_EQ(again.back().b, shape.back().b) << "the same seed, the same bolt";
}

TEST(Storm, TBringsAStormOfRainPAndKEndIt) {
  ViewState s;
  Camera c;
  press_key(Key::T, s, c);
  EXPECT_TRUE(s.storm);
  EXPECT_TRUE(s.rain);
  press_key(Key::T, s, c);
  EXPECT_FALSE(s.storm);
  EXPECT_FALSE(s.rain) << "T again ends the storm and its rain";
  press_key(Key::T, s, c);
  press_key(Key::K, s, c);
  EXPECT_FALSE(s.storm);
  EXPECT_FALSE(s.rain);
  EXPECT_TRUE(s.snow);
  press_key(Key::T, s, c);
  EXPECT_FALSE(s.snow) << "a storm ends the snow";
  press_key(Key::P, s, c);
  EXPECT_FALSE(s.storm) << "P ends the rain, and the storm with it";
}

TEST(Storm, TheFlashLightsTheFrameAtAStrikeAndTheStormIsDarkerThanRain) {
  SceneLook look;
  ViewState s;
  s.storm = s.rain = true;
  Environment env;
  env.seed = 5;
  env.snap(s);
  const Strike first = strike(5, 0);
  env.storm_clock = first.time + 0.01f;
  const FrameState at = frame_state(look, env, s);
  EXPECT_GT(at.flash, 0.5f);
  ASSERT_TRUE(at.bolt);
  EXPECT_EQ(at.bolt->index, 0);
  EXPECT_GT(glm::dot(glm::vec2(-at.flash_direction.x, -at.flash_direction.z), glm::vec2(std::cos(first.azimuth), std::sin(first.azimuth))), 0.7f)
      << "its light comes from the bolt's side";
  env.storm_clock = first.time + 0.5f;
  const FrameState after = frame_state(look, env, s);
  EXPECT_EQ(after.flash, 0.0f);
  EXPECT_FALSE(after.bolt);
  ViewState rain;
  rain.rain = true;
  Environment wet;
  wet.snap(rain);
  EXPECT_LT(after.light_color.r, frame_state(look, wet, rain).light_color.r) << "darker than rain";
  EXPECT_LT(after.ambient.g, frame_state(look, wet, rain).ambient.g);
}

TEST(Storm, ThunderIsSynthesisedLongerAndDullerFarAway) {
  const std::vector<float> near = thunder_samples(300, 1), far = thunder_samples(2400, 1);
  EXPECT_GT(far.size(), near.size()) << "a far clap rolls on longer";
  auto roughness = [](const std::vector<float>& v) {
    double d = 0, e = 0;
    for (size_t i = 1; i < v.size(); ++i) {
      d += std::abs(v[i] - v[i - 1]);
      e += std::abs(v[i]);
    }
    return d / e;
  };
  EXPECT_GT(roughness(near), roughness(far) * 1.5) << "a far one has lost its crack";
  float peak = 0;
  for (float x : near) peak = std::max(peak, std::abs(x));
  EXPECT_LE(peak, 1.0f);
  EXPECT_GT(peak, 0.5f);
  EXPECT_EQ(thunder_samples(300, 1), near) << "the same seed, the same clap";
}
