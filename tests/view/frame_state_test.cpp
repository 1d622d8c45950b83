// The frame's state as a function of the scene's look, the environment and the toggles.
#include <gtest/gtest.h>

#include <algorithm>

#include "runtime/frame_state.h"
#include "runtime/runtime.h"

using namespace meadow::view;

TEST(FrameState, DayIsLitByTheSunAndNightByTheMoon) {
  SceneLook look;
  ViewState s;
  Environment env;
  env.snap(s);
  const FrameState day = frame_state(look, env, s);
  EXPECT_EQ(day.night, 0.0f);
  EXPECT_NEAR(glm::length(glm::normalize(day.light_direction) - glm::normalize(look.sun_direction)), 0.0f, 1e-5f);
  EXPECT_EQ(day.light_color, look.sun_color);
  EXPECT_EQ(day.ambient, look.day_ambient);
  s.night = true;
  env.snap(s);
  const FrameState night = frame_state(look, env, s);
  EXPECT_EQ(night.night, 1.0f);
  EXPECT_EQ(night.ambient, look.night_ambient);
  EXPECT_LT(glm::length(night.light_color), glm::length(day.light_color));
}

TEST(FrameState, PointLightsAndFogFollowTheirToggles) {
  SceneLook look;
  look.point_lights.push_back({{1, 2, 3}, {1, 0.5f, 0.2f}, 8});
  ViewState s;
  Environment env;
  EXPECT_EQ(frame_state(look, env, s).point_lights.size(), 1u);
  EXPECT_EQ(frame_state(look, env, s).fog_density, 0.0f);
  s.point_lights = false;
  s.fog = true;
  s.fog_density = 0.02f;
  EXPECT_TRUE(frame_state(look, env, s).point_lights.empty());
  EXPECT_EQ(frame_state(look, env, s).fog_density, 0.02f);
}

TEST(FrameState, NightOnlyLampsAreDarkByDayAndComeUpWithTheDusk) {
  SceneLook look;
  look.point_lights.push_back({{0, 3, 0}, {1, 0.8f, 0.4f}, 10, true});   // a street lamp
  look.point_lights.push_back({{5, 1, 0}, {1, 0.4f, 0.1f}, 12, false});  // a campfire
  ViewState s;
  Environment env;
  auto lamp_level = [&] {
    const FrameState f = frame_state(look, env, s);
    for (const PointLight& l : f.point_lights)
      if (l.night_only) return l.color.r;
    return 0.0f;
  };
  const FrameState day = frame_state(look, env, s);
  ASSERT_EQ(day.point_lights.size(), 1u) << "by day only the campfire shines";
  EXPECT_FALSE(day.point_lights[0].night_only);
  EXPECT_EQ(day.point_lights[0].color, look.point_lights[1].color);
  float prev = 0;
  for (int i = 1; i <= 20; ++i) {
    env.night = float(i) / 20.0f;
    const float level = lamp_level();
    EXPECT_GT(level, prev) << "the lamp comes up steadily, at " << env.night;
    EXPECT_LT(level - prev, 0.2f) << "no jump, at " << env.night;
    prev = level;
  }
  EXPECT_EQ(prev, 1.0f) << "full at night";
  EXPECT_EQ(frame_state(look, env, s).point_lights.size(), 2u);
  s.point_lights = false;
  EXPECT_TRUE(frame_state(look, env, s).point_lights.empty()) << "L switches the lamps too";
}

namespace {
float luminance(glm::vec3 c) { return glm::dot(c, glm::vec3(0.2126f, 0.7152f, 0.0722f)); }
}  // namespace

TEST(FrameState, NTakesSecondsFromDayToNightNotAFrame) {
  ViewState s;
  Environment env;
  s.night = true;
  env.step(s, 1.0f / 60.0f);
  EXPECT_GT(env.night, 0.0f);
  EXPECT_LT(env.night, 0.01f);
  for (int i = 0; i < 60 * 2; ++i) env.step(s, 1.0f / 60.0f);
  EXPECT_GT(env.night, 0.3f);
  EXPECT_LT(env.night, 0.6f) << "two seconds in, mid-way";
  for (int i = 0; i < 60 * 4; ++i) env.step(s, 1.0f / 60.0f);
  EXPECT_EQ(env.night, 1.0f);
  s.night = false;
  env.step(s, 1.0f);
  EXPECT_LT(env.night, 1.0f) << "and back";
}

TEST(FrameState, DuskIsContinuousAndDarkensSteadily) {
  SceneLook look;
  ViewState s;
  Environment env;
  FrameState prev = frame_state(look, env, s);
  for (int i = 1; i <= 100; ++i) {
    env.night = float(i) / 100.0f;
    const FrameState f = frame_state(look, env, s);
    // The light on a level field: the key light's share plus the ambient.
    const float field = luminance(f.light_color) * std::max(0.0f, -glm::normalize(f.light_direction).y) + luminance(f.ambient);
    const float before = luminance(prev.light_color) * std::max(0.0f, -glm::normalize(prev.light_direction).y) +
                         luminance(prev.ambient);
    EXPECT_LE(field, before + 1e-4f) << "at " << env.night;
    EXPECT_LT(std::abs(f.night - prev.night), 0.05f) << "the sky blends, no jump";
    EXPECT_LT(glm::length(f.ambient - prev.ambient), 0.02f);
    prev = f;
  }
}

TEST(FrameState, TheSunSetsReddeningAndTheMoonRisesOppositeIt) {
  SceneLook look;
  ViewState s;
  Environment env;
  const FrameState day = frame_state(look, env, s);
  env.night = 0.55f;  // the sun low in the sky
  const FrameState low = frame_state(look, env, s);
  EXPECT_GT(-glm::normalize(low.light_direction).y, 0.0f) << "still up";
  EXPECT_LT(-glm::normalize(low.light_direction).y, -glm::normalize(day.light_direction).y) << "lower";
  EXPECT_GT(low.light_color.r / low.light_color.b, day.light_color.r / day.light_color.b * 1.3f) << "redder";
  env.night = 1.0f;
  const FrameState night = frame_state(look, env, s);
  const glm::vec3 sun = glm::normalize(look.sun_direction), moon = glm::normalize(night.light_direction);
  EXPECT_NEAR(moon.y, sun.y, 1e-4f) << "as high as the sun was";
  EXPECT_NEAR(moon.x, -sun.x, 1e-4f) << "from the other side";
  EXPECT_NEAR(moon.z, -sun.z, 1e-4f);
  EXPECT_EQ(night.light_color, look.moon_color);
}

TEST(FrameState, FiveAndSixTurnTheSunRoundAtTheSameHeight) {
  SceneLook look;
  ViewState s;
  Environment env;
  Camera c({0, 1, 0}, {0, 1, -1});
  auto xz = [](glm::vec3 v) { return glm::vec2(v.x, v.z); };
  const glm::vec3 a = frame_state(look, env, s).light_direction;
  for (int i = 0; i < 18; ++i) ASSERT_TRUE(press_key(Key::Num6, s, c).handled);  // 5 degrees a press
  const glm::vec3 b = frame_state(look, env, s).light_direction;
  EXPECT_NEAR(a.y, b.y, 1e-5f) << "the same height";
  EXPECT_NEAR(glm::dot(xz(a), xz(b)), 0.0f, 1e-4f) << "a quarter turn round";
  for (int i = 0; i < 36; ++i) ASSERT_TRUE(press_key(Key::Num5, s, c).handled);
  const glm::vec3 other_way = frame_state(look, env, s).light_direction;
  EXPECT_NEAR(other_way.y, a.y, 1e-5f);
  EXPECT_NEAR(glm::dot(xz(a), xz(other_way)), 0.0f, 1e-4f) << "a quarter turn the other way";
  EXPECT_NEAR(glm::dot(xz(b), xz(other_way)), -glm::dot(xz(a), xz(a)), 1e-4f) << "5 turns back the way 6 turned";
  for (int i = 0; i < 18; ++i) press_key(Key::Num6, s, c);
  EXPECT_LT(glm::length(frame_state(look, env, s).light_direction - a), 1e-5f) << "and back where it was";
}

TEST(FrameState, RainSetsInAndTheGroundWetsOverSecondsAndDriesSlower) {
  SceneLook look;
  look.rain_drops = 8000;
  ViewState s;
  Environment env;
  EXPECT_EQ(frame_state(look, env, s).rain_drops, 0u);
  s.rain = true;
  env.step(s, 0.5f);
  const FrameState half = frame_state(look, env, s);
  EXPECT_GT(half.rain_drops, 2000u);
  EXPECT_LT(half.rain_drops, 6000u);
  EXPECT_GT(half.wetness, 0.0f);
  EXPECT_LT(half.wetness, 0.3f) << "surfaces take seconds to wet";
  EXPECT_LT(half.light_color.r, look.sun_color.r) << "clouds dim the sun";
  for (int i = 0; i < 10; ++i) env.step(s, 0.5f);
  EXPECT_EQ(frame_state(look, env, s).rain_drops, 8000u);
  EXPECT_EQ(env.wetness, 1.0f);
  s.rain = false;
  env.step(s, 2.0f);
  EXPECT_EQ(frame_state(look, env, s).rain_drops, 0u) << "the rain stops within a second";
  EXPECT_GT(env.wetness, 0.7f) << "but the ground dries over seconds";
}

TEST(FrameState, KAndPAreExclusiveWeathers) {
  ViewState s;
  Camera c;
  press_key(Key::K, s, c);
  EXPECT_TRUE(s.snow);
  press_key(Key::P, s, c);
  EXPECT_TRUE(s.rain);
  EXPECT_FALSE(s.snow) << "rain ends the snow";
  press_key(Key::K, s, c);
  EXPECT_TRUE(s.snow);
  EXPECT_FALSE(s.rain) << "snow ends the rain";
  press_key(Key::K, s, c);
  EXPECT_FALSE(s.snow) << "K again ends it";
  EXPECT_FALSE(s.rain);
}

TEST(FrameState, SnowSettlesOverTwentySecondsAndMeltsOverAMinuteUnderAColderGreyerSky) {
  SceneLook look;
  ViewState s;
  Environment env;
  const FrameState clear = frame_state(look, env, s);
  EXPECT_EQ(clear.snow_flakes, 0u);
  EXPECT_EQ(clear.snow_cover, 0.0f);
  s.snow = true;
  for (int i = 0; i < 10; ++i) env.step(s, 1.0f);
  const FrameState ten = frame_state(look, env, s);
  EXPECT_EQ(ten.snow_flakes, look.snow_flakes) << "it has set in";
  EXPECT_NEAR(ten.snow_cover, 0.5f, 0.01f) << "half settled after 10 s";
  EXPECT_GT(ten.overcast, 0.3f) << "the sky greys";
  EXPECT_LT(ten.overcast, frame_state(look, Environment{0, 1, 1}, ViewState{}).overcast) << "less than under rain";
  EXPECT_LT(ten.light_color.r / ten.light_color.b, look.sun_color.r / look.sun_color.b) << "a colder light";
  for (int i = 0; i < 10; ++i) env.step(s, 1.0f);
  EXPECT_EQ(env.snow_cover, 1.0f) << "white after 20 s";
  s.snow = false;
  env.step(s, 3.0f);
  EXPECT_EQ(frame_state(look, env, s).snow_flakes, 0u) << "it stops falling within seconds";
  EXPECT_NEAR(env.snow_cover, 0.95f, 0.01f) << "and melts slowly";
  for (int i = 0; i < 56; ++i) env.step(s, 1.0f);
  EXPECT_GT(env.snow_cover, 0.0f) << "not gone before a minute";
  env.step(s, 2.0f);
  EXPECT_EQ(env.snow_cover, 0.0f) << "gone after a minute";
}

TEST(SkyLight, AnEvenSkyLightsEveryFaceAlikeAndAnUpperSkyLightsFacesThatLookUp) {
  // A constant sky of radiance L lights a white diffuse surface to L whichever way it faces.
  const SkyLight even = sky_light_from_function([](glm::vec3) { return glm::vec3(0.5f, 0.6f, 0.7f); });
  for (const glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::normalize(glm::vec3(1, 1, -1))}) {
    const glm::vec3 e = even.eval(n);
    EXPECT_NEAR(e.r, 0.5f, 0.01f);
    EXPECT_NEAR(e.b, 0.7f, 0.01f);
  }
  // Light from the upper hemisphere only (a sky over black ground): a face looking up gets all
  // of it, a wall about half, a face looking down almost none.
  const SkyLight upper = sky_light_from_function([](glm::vec3 d) { return glm::vec3(d.y > 0 ? 1.0f : 0.0f); });
  EXPECT_NEAR(upper.eval({0, 1, 0}).r, 1.0f, 0.08f);
  EXPECT_NEAR(upper.eval({1, 0, 0}).r, 0.5f, 0.05f);
  EXPECT_LT(upper.eval({0, -1, 0}).r, 0.08f);
}

TEST(SkyLight, ACubemapLightsFromAboveTheHorizonOnlyWhateverItShowsBelow) {
  // The default scene's cube faces show haze below the horizon, for the eye; that is ground, not
  // sky, and the ground's light is FrameState's bounce. An even grey cubemap lights a face looking
  // up with all of it, a wall with about half and a face looking down with almost none.
  const uint32_t size = 8;
  std::array<std::vector<uint8_t>, 6> faces;
  for (auto& f : faces) f.assign(size_t(size) * size * 4, 128);
  const SkyLight s = sky_light_from_faces(faces, size, false);
  ASSERT_TRUE(s.valid);
  const float l = 128.0f / 255.0f;
  EXPECT_NEAR(s.eval({0, 1, 0}).r, l, 0.08f * l);
  EXPECT_NEAR(s.eval({1, 0, 0}).r, 0.5f * l, 0.05f * l);
  EXPECT_NEAR(s.eval({0, 0, -1}).g, 0.5f * l, 0.05f * l);
  EXPECT_LT(s.eval({0, -1, 0}).b, 0.08f * l);
  // Faces of the wrong size are no sky light.
  faces[3].resize(4);
  EXPECT_FALSE(sky_light_from_faces(faces, size, false).valid);
}

// A fire's light flickers (deterministically in time, so a fixed clock gives the same frame);
// the other lights do not.
TEST(FrameState, AFiresLightFlickersAndTheLampsDoNot) {
  SceneLook look;
  look.point_lights.push_back({{-12, 0.5f, -4}, {6, 3, 0.9f}, 10, false, true});  // a campfire's
  look.point_lights.push_back({{6, 4, 8}, {5, 5, 5}, 12});                        // a lamp
  ViewState s;
  Environment env;
  float lo = 1e9f, hi = 0;
  for (int i = 0; i < 200; ++i) {
    const float t = 0.05f * float(i);
    const FrameState f = frame_state(look, env, s);
    ASSERT_EQ(f.point_lights.size(), 2u);
    EXPECT_TRUE(f.point_lights[0].flickers);
    EXPECT_EQ(flicker(f.point_lights[1], t), 1.0f) << "a lamp does not flicker";
    const float k = flicker(f.point_lights[0], t);
    EXPECT_EQ(k, fire_flicker(t, 0.37f * -12.0f + 0.61f * -4.0f));
    EXPECT_EQ(k, flicker(f.point_lights[0], t)) << "the same at the same time";
    lo = std::min(lo, k);
    hi = std::max(hi, k);
  }
  EXPECT_GT(lo, 0.6f);
  EXPECT_LT(hi, 1.35f);
  EXPECT_GT(hi - lo, 0.2f) << "it visibly flickers";
}
