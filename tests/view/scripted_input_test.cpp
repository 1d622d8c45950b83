// The command line's script without a window: --press's keys one a counted frame, --hold's
// keys, --views' cameras, the time step and the frame count.
#include <gtest/gtest.h>

#include "scripted_input.h"

using namespace meadow;
using view::Key;

TEST(ScriptedInput, GivesEachPressOnceInOrder) {
  view::ViewerSettings st;
  st.presses = {Key::N, Key::F, Key::Num7};
  view::ScriptedInput script(st);
  EXPECT_EQ(script.next_press(), Key::N);
  EXPECT_EQ(script.next_press(), Key::F);
  EXPECT_EQ(script.next_press(), Key::Num7);
  EXPECT_EQ(script.next_press(), std::nullopt);
  EXPECT_EQ(script.next_press(), std::nullopt);
}

TEST(ScriptedInput, HoldsTheHeldKeysDown) {
  view::ViewerSettings st;
  st.held = {Key::W, Key::E};
  view::ScriptedInput script(st);
  view::InputState input;
  script.hold(input);
  EXPECT_TRUE(input.is_held(Key::W));
  EXPECT_TRUE(input.is_held(Key::E));
  EXPECT_FALSE(input.is_held(Key::S));
}

TEST(ScriptedInput, HeadlessStepsAFixedSixtiethUnlessToldOtherwise) {
  view::ViewerSettings window;
  EXPECT_FLOAT_EQ(view::ScriptedInput(window).step(0.02f), 0.02f) << "a window takes real time";
  EXPECT_FLOAT_EQ(view::ScriptedInput(window).step(3.0f), 0.1f) << "a stall moves the camera at most 0.1 s";
  view::ViewerSettings headless;
  headless.headless = true;
  EXPECT_FLOAT_EQ(view::ScriptedInput(headless).step(3.0f), 1.0f / 60.0f);
  headless.fixed_dt = 0.5f;
  EXPECT_FLOAT_EQ(view::ScriptedInput(headless).step(0.01f), 0.5f);
  window.fixed_dt = 0.25f;
  EXPECT_FLOAT_EQ(view::ScriptedInput(window).step(0.01f), 0.25f);
}

TEST(ScriptedInput, CountsFramesByFramesElseViewsElseOneHeadless) {
  view::ViewerSettings st;
  EXPECT_EQ(view::ScriptedInput(st).frame_limit(), 0) << "a window runs until it is closed";
  EXPECT_FALSE(view::ScriptedInput(st).done(1000));
  st.headless = true;
  EXPECT_EQ(view::ScriptedInput(st).frame_limit(), 1);
  st.views = {{glm::vec3(0), glm::vec3(1)}, {glm::vec3(2), glm::vec3(3)}};
  EXPECT_EQ(view::ScriptedInput(st).frame_limit(), 2);
  st.frames = 5;
  view::ScriptedInput script(st);
  EXPECT_EQ(script.frame_limit(), 5);
  EXPECT_FALSE(script.last_frame(3));
  EXPECT_TRUE(script.last_frame(4));
  EXPECT_FALSE(script.done(4));
  EXPECT_TRUE(script.done(5));
}

TEST(ScriptedInput, GivesCountedFrameIItsView) {
  view::ViewerSettings st;
  st.views = {{glm::vec3(0), glm::vec3(1)}, {glm::vec3(2), glm::vec3(3)}};
  view::ScriptedInput script(st);
  ASSERT_NE(script.view(1), nullptr);
  EXPECT_EQ(script.view(1)->first, glm::vec3(2));
  EXPECT_EQ(script.view(0)->second, glm::vec3(1));
  EXPECT_EQ(script.view(2), nullptr);
}
