// The window's panel, without a window: what its widgets hand back (PanelValues) changes the
// same state as the keys do.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/frame_state.h"
#include "runtime/panel.h"
#include "runtime/runtime.h"

using namespace meadow::view;

namespace {

// The controls the panel and the keys share.
struct Controls {
  ViewState state;
  Environment env;
  MotionSettings motion;

  void press(Key k) { press_key(k, state, Camera({1, 2, 3}, {1, 2, 0})); }
  // What the panel does when one of its widgets changes a value.
  template <class Edit>
  void panel(Edit edit) {
    PanelValues v = panel_values(state, env, motion);
    edit(v);
    apply_panel(v, state, env, motion);
  }
  void step(float seconds) {
    for (int i = 0; i < int(seconds * 60.0f); ++i) env.step(state, 1.0f / 60.0f);
  }
};

// Every toggle the panel and the keys reach.
void expect_same(const ViewState& a, const ViewState& b) {
  EXPECT_EQ(a.rain, b.rain);
  EXPECT_EQ(a.snow, b.snow);
  EXPECT_EQ(a.storm, b.storm);
  EXPECT_EQ(a.night, b.night);
  EXPECT_EQ(a.night_goal(), b.night_goal());
  EXPECT_EQ(a.fog, b.fog);
  EXPECT_EQ(a.fog_density, b.fog_density);
  EXPECT_EQ(a.point_lights, b.point_lights);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.sun_angle_degrees, b.sun_angle_degrees);
  EXPECT_EQ(a.overlay, b.overlay);
}

void expect_same(const Environment& a, const Environment& b) {
  EXPECT_EQ(a.night, b.night);
  EXPECT_EQ(a.rain, b.rain);
  EXPECT_EQ(a.wetness, b.wetness);
  EXPECT_EQ(a.snow, b.snow);
  EXPECT_EQ(a.snow_cover, b.snow_cover);
  EXPECT_EQ(a.storm, b.storm);
  EXPECT_EQ(a.storm_clock, b.storm_clock);
}

Controls in_weather(Weather w) {
  Controls c;
  set_weather(c.state, w);
  c.env.snap(c.state);
  return c;
}

}  // namespace

TEST(Panel, EachWeatherIsTheStateItsKeyGives) {
  const struct {
    Weather from, to;
    Key key;
  } cases[] = {
      {Weather::Clear, Weather::Rain, Key::P},  {Weather::Clear, Weather::Storm, Key::T},
      {Weather::Clear, Weather::Snow, Key::K},  {Weather::Rain, Weather::Clear, Key::P},
      {Weather::Storm, Weather::Clear, Key::T}, {Weather::Snow, Weather::Clear, Key::K},
      {Weather::Rain, Weather::Snow, Key::K},   {Weather::Snow, Weather::Rain, Key::P},
      {Weather::Rain, Weather::Storm, Key::T},  {Weather::Snow, Weather::Storm, Key::T},
  };
  for (const auto& t : cases) {
    SCOPED_TRACE(int(t.from) * 10 + int(t.to));
    Controls by_key = in_weather(t.from), by_panel = in_weather(t.from);
    by_key.press(t.key);
    by_panel.panel([&](PanelValues& v) { v.weather = t.to; });
    EXPECT_EQ(weather(by_panel.state), t.to);
    expect_same(by_panel.state, by_key.state);
    by_key.step(3.0f);
    by_panel.step(3.0f);
    expect_same(by_panel.env, by_key.env);
  }
}

TEST(Panel, TheTimeOfDayReachesTheNightThatNReaches) {
  Controls by_key, by_panel;
  by_key.press(Key::N);
  by_key.step(5.5f);  // N's change takes 5 s
  by_panel.panel([](PanelValues& v) { v.night = 1.0f; });
  EXPECT_EQ(by_panel.env.night, 1.0f) << "the slider is the change: the world follows it at once";
  by_panel.step(5.5f);
  expect_same(by_panel.state, by_key.state);
  expect_same(by_panel.env, by_key.env);
  const SceneLook look;
  const FrameState a = frame_state(look, by_panel.env, by_panel.state), b = frame_state(look, by_key.env, by_key.state);
  EXPECT_EQ(a.night, b.night);
  EXPECT_EQ(a.light_direction, b.light_direction);
  EXPECT_EQ(a.light_color, b.light_color);
  EXPECT_EQ(panel_values(by_key.state, by_key.env, by_key.motion).night, 1.0f) << "the slider shows N's night";
}

TEST(Panel, AnEveningStaysUntilNTakesItAllTheWay) {
  Controls c;
  c.panel([](PanelValues& v) { v.night = 0.7f; });
  c.step(10.0f);
  EXPECT_EQ(c.env.night, 0.7f);
  EXPECT_TRUE(c.state.night);
  c.press(Key::N);  // from the evening back to day, over N's own seconds
  c.step(2.0f);
  EXPECT_GT(c.env.night, 0.0f);
  EXPECT_LT(c.env.night, 0.7f);
  c.step(4.0f);
  EXPECT_EQ(c.env.night, 0.0f);
  c.panel([](PanelValues& v) { v.night = 0.3f; });
  c.press(Key::N);
  c.step(6.0f);
  EXPECT_EQ(c.env.night, 1.0f) << "from a day's level, N goes to night";
}

TEST(Panel, FogDensityMovesAsSevenAndEightStepIt) {
  Controls by_key, by_panel;
  for (Key k : {Key::Num7, Key::Num7, Key::Num8, Key::F}) {
    by_key.press(k);
    by_panel.panel([&](PanelValues& v) {
      if (k == Key::Num7) v.fog_density += by_panel.state.fog_step;
      if (k == Key::Num8) v.fog_density -= by_panel.state.fog_step;
      if (k == Key::F) v.fog = !v.fog;
    });
    expect_same(by_panel.state, by_key.state);
  }
  by_panel.panel([](PanelValues& v) { v.fog_density = 1.0f; });
  EXPECT_EQ(by_panel.state.fog_density, kMaxFogDensity) << "no denser than 7 goes";
  for (int i = 0; i < 100; ++i) by_key.press(Key::Num7);
  EXPECT_EQ(by_key.state.fog_density, by_panel.state.fog_density);
  by_panel.panel([](PanelValues& v) { v.fog_density = -1.0f; });
  EXPECT_EQ(by_panel.state.fog_density, 0.0f);
}

TEST(Panel, RenderModesLampsSunAndOverlayAreTheirKeys) {
  const struct {
    Key key;
    void (*edit)(PanelValues&);
  } cases[] = {
      {Key::Num1, [](PanelValues& v) { v.mode = RenderMode::Wireframe; }},
      {Key::Num2, [](PanelValues& v) { v.mode = RenderMode::Points; }},
      {Key::Num3, [](PanelValues& v) { v.mode = RenderMode::Solid; }},
      {Key::L, [](PanelValues& v) { v.lamps = !v.lamps; }},
      {Key::L, [](PanelValues& v) { v.lamps = !v.lamps; }},
      {Key::Num6, [](PanelValues& v) { v.sun_angle_degrees += 5.0f; }},
      {Key::Num5, [](PanelValues& v) { v.sun_angle_degrees -= 5.0f; }},
      {Key::Num5, [](PanelValues& v) { v.sun_angle_degrees -= 5.0f; }},
      {Key::H, [](PanelValues& v) { v.overlay = !v.overlay; }},
  };
  Controls by_key, by_panel;
  for (const auto& t : cases) {
    SCOPED_TRACE(key_name(t.key));
    by_key.press(t.key);
    by_panel.panel(t.edit);
    expect_same(by_panel.state, by_key.state);
  }
}

TEST(Panel, ShowsTheSunAngleOnceRoundAndChangesNothingItWasNotTold) {
  Controls c;
  for (int i = 0; i < 74; ++i) c.press(Key::Num6);  // 370 degrees: 10 past once round
  EXPECT_NEAR(panel_values(c.state, c.env, c.motion).sun_angle_degrees, 10.0f, 1e-4f);
  c.state.fog_density = 0.5f;  // a scene's own, denser than 7 goes
  c.press(Key::N);
  c.step(2.0f);
  const Controls before = c;
  c.panel([](PanelValues&) {});
  expect_same(c.state, before.state);
  expect_same(c.env, before.env);
  EXPECT_FALSE(c.state.night_level.has_value()) << "N's change goes on";
  EXPECT_EQ(c.motion.move_speed, before.motion.move_speed);
}

TEST(Panel, CameraSpeedIsTheSpeedTheMovingKeysMoveAt) {
  Controls c;
  c.panel([](PanelValues& v) { v.move_speed = 12.0f; });
  Camera cam({0, 0, 0}, {0, 0, -1});
  InputState w;
  w.held[int(Key::W)] = true;
  for (int i = 0; i < 60; ++i) apply_motion(w, c.state, c.motion, 1.0f / 60.0f, cam);
  EXPECT_NEAR(cam.position().z, -12.0f, 1e-3f);
  c.panel([](PanelValues& v) { v.move_speed = 1e6f; });
  EXPECT_EQ(c.motion.move_speed, kFastestMove);
  c.panel([](PanelValues& v) { v.move_speed = 0.0f; });
  EXPECT_EQ(c.motion.move_speed, kSlowestMove) << "the camera never stops moving";
}

TEST(Panel, F1ShowsAndHidesIt) {
  Controls c;
  EXPECT_TRUE(c.state.panel) << "shown at first, in a window";
  EXPECT_EQ(key_from_name("f1"), Key::F1);
  EXPECT_STREQ(key_name(Key::F1), "F1");
  c.press(Key::F1);
  EXPECT_FALSE(c.state.panel);
  c.press(Key::F1);
  EXPECT_TRUE(c.state.panel);
}

TEST(FrameTimes, KeepsTheLastHundredAndTwentyOldestFirst) {
  FrameTimes t;
  EXPECT_EQ(t.count(), 0u);
  EXPECT_EQ(t.latest(), 0.0f);
  EXPECT_EQ(t.mean(), 0.0f);
  for (int i = 1; i <= 3; ++i) t.add(float(i));
  EXPECT_EQ(t.count(), 3u);
  EXPECT_EQ(t.offset(), 0u);
  EXPECT_EQ(t.latest(), 3.0f);
  EXPECT_EQ(t.mean(), 2.0f);
  EXPECT_EQ(t.max(), 3.0f);
  for (int i = 4; i <= 130; ++i) t.add(float(i));
  EXPECT_EQ(t.count(), FrameTimes::kFrames);
  EXPECT_EQ(t.values()[t.offset()], 11.0f) << "the oldest of the last 120";
  EXPECT_EQ(t.latest(), 130.0f);
  EXPECT_EQ(t.max(), 130.0f);
  EXPECT_NEAR(t.mean(), (11.0f + 130.0f) / 2.0f, 1e-3f);
}
