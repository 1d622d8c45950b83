// The frame's state as a function of the scene's look, the environment and the toggles.
#include <gtest/gtest.h>

#include "runtime/frame_state.h"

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
