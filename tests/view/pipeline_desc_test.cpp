// Pipeline descriptions: the zero value is the default state, and resolve() makes every field
// concrete, without a GL context.
#include <gtest/gtest.h>

#include "runtime/pipeline_desc.h"

using namespace meadow::view;

TEST(PipelineDesc, TheZeroDescriptionIsTheDefaultState) {
  const PipelineState s = resolve({});
  EXPECT_TRUE(s.depth_test);
  EXPECT_EQ(s.depth_func, DepthFunc::Greater);  // nearer passes, in the camera's reversed depth
  EXPECT_TRUE(s.depth_write);
  EXPECT_TRUE(s.color_write);
  EXPECT_EQ(s.blend, BlendMode::Off);
  EXPECT_EQ(s.cull, CullMode::Back);
  EXPECT_EQ(s.fill, FillMode::Solid);
  EXPECT_FALSE(s.alpha_to_coverage);
  EXPECT_FALSE(s.depth_clamp);
  EXPECT_EQ(s.slope_bias, 0.0f);
  EXPECT_EQ(s, PipelineState{});
}

TEST(PipelineDesc, ADescriptionChangesOnlyWhatItNames) {
  const PipelineState s = resolve({.depth_compare = DepthCompare::Equal, .depth_write = Switch::Off});
  PipelineState want;
  want.depth_func = DepthFunc::Equal;
  want.depth_write = false;
  EXPECT_EQ(s, want);
  EXPECT_EQ(resolve({.blend = BlendMode::Alpha}).blend, BlendMode::Alpha);
  EXPECT_EQ(resolve({.cull = CullMode::None}).cull, CullMode::None);
  EXPECT_TRUE(resolve({.alpha_to_coverage = Switch::On}).alpha_to_coverage);
  EXPECT_FALSE(resolve({.color_write = Switch::Off}).color_write);
  const PipelineState biased = resolve({.slope_bias = 2.0f, .constant_bias = 4.0f});
  EXPECT_EQ(biased.slope_bias, 2.0f);
  EXPECT_EQ(biased.constant_bias, 4.0f);
}

TEST(PipelineDesc, NoDepthTestMeansNoDepthWrites) {
  // GL writes no depth without the test; the resolved state says so instead of lying.
  const PipelineState s = resolve({.depth_compare = DepthCompare::Off, .depth_write = Switch::On});
  EXPECT_FALSE(s.depth_test);
  EXPECT_FALSE(s.depth_write);
  EXPECT_EQ(s.depth_func, DepthFunc::Greater);
}

TEST(PipelineDesc, NearerMeansGreaterOnReversedDepthAndLessOnStandard) {
  // The camera's depth runs 1 (near) to 0 (far); the shadow maps' and the sky occluder's 0 to 1.
  EXPECT_EQ(resolve({.depth_compare = DepthCompare::Nearer}).depth_func, DepthFunc::Greater);
  EXPECT_EQ(resolve({.depth_compare = DepthCompare::NearerOrEqual}).depth_func, DepthFunc::GreaterEqual);
  EXPECT_EQ(resolve({.depth_order = DepthOrder::Reversed}).depth_func, DepthFunc::Greater);
  EXPECT_EQ(resolve({.depth_order = DepthOrder::Standard}).depth_func, DepthFunc::Less);
  EXPECT_EQ(resolve({.depth_compare = DepthCompare::NearerOrEqual, .depth_order = DepthOrder::Standard}).depth_func,
            DepthFunc::LessEqual);
  // Equal and Always do not depend on the order.
  for (DepthOrder o : {DepthOrder::Reversed, DepthOrder::Standard}) {
    EXPECT_EQ(resolve({.depth_compare = DepthCompare::Equal, .depth_order = o}).depth_func, DepthFunc::Equal);
    EXPECT_EQ(resolve({.depth_compare = DepthCompare::Always, .depth_order = o}).depth_func, DepthFunc::Always);
  }
  // Each buffer is cleared to its far end.
  EXPECT_EQ(far_depth(DepthOrder::Reversed), 0.0f);
  EXPECT_EQ(far_depth(DepthOrder::Default), 0.0f);
  EXPECT_EQ(far_depth(DepthOrder::Standard), 1.0f);
}

TEST(PipelineDesc, SwitchesSpelledOutOverrideTheirDefaults) {
  EXPECT_TRUE(resolve({.depth_write = Switch::On}).depth_write);
  EXPECT_FALSE(resolve({.depth_write = Switch::Off}).depth_write);
  EXPECT_TRUE(resolve({.color_write = Switch::On}).color_write);
  EXPECT_FALSE(resolve({.alpha_to_coverage = Switch::Off}).alpha_to_coverage);
  EXPECT_TRUE(resolve({.depth_clamp = Switch::On}).depth_clamp);
}

TEST(PipelineDesc, AMirroredViewWindsClockwiseAndClipsAtItsPlane) {
  EXPECT_FALSE(resolve({}).front_clockwise);
  EXPECT_FALSE(resolve({}).clip_plane);
  const PipelineState m = resolve({.cull = CullMode::Back, .mirrored = Switch::On});
  EXPECT_TRUE(m.front_clockwise);
  EXPECT_TRUE(m.clip_plane);
  EXPECT_EQ(m.cull, CullMode::Back) << "still the back faces, which now wind the other way";
}
