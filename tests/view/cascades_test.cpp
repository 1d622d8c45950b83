// Shadow cascades fitted without GL: practical splits, slices inside their cascades, and stable
// fitting (a camera that moves by less than a texel does not move the shadow map's texels).
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/cascades.h"

using namespace meadow::view;

namespace {
CascadeInput valley_camera() {
  CascadeInput in;
  in.eye = {27, 8, -3.5f};
  in.forward = glm::normalize(glm::vec3(0, 2, 0) - in.eye);
  in.fov_y_radians = glm::radians(60.0f);
  in.aspect = 16.0f / 9.0f;
  in.near_plane = 0.1f;
  in.shadow_distance = 80;
  in.light_direction = glm::normalize(glm::vec3(-0.4f, -0.8f, -0.45f));
  in.scene_min = {-50, -5, -50};
  in.scene_max = {50, 40, 50};
  in.map_size = 1024;
  return in;
}

glm::vec3 clip_of(const Cascade& c, glm::vec3 p) {
  const glm::vec4 q = c.view_proj * glm::vec4(p, 1.0f);
  return glm::vec3(q) / q.w;
}
}  // namespace

TEST(Cascades, PracticalSplitsLieBetweenUniformAndLogarithmic) {
  const auto uniform = cascade_splits(0.1f, 90, 0.0f), logarithmic = cascade_splits(0.1f, 90, 1.0f),
             practical = cascade_splits(0.1f, 90, 0.6f);
  EXPECT_NEAR(uniform[0], 0.1f + 89.9f / 3, 1e-3f);
  EXPECT_NEAR(logarithmic[0], 0.1f * std::pow(900.0f, 1.0f / 3), 1e-3f);
  for (int i = 0; i < kCascades - 1; ++i) {
    EXPECT_LT(logarithmic[size_t(i)], practical[size_t(i)]);
    EXPECT_LT(practical[size_t(i)], uniform[size_t(i)]);
    EXPECT_LT(practical[size_t(i)], practical[size_t(i) + 1]);
  }
  EXPECT_EQ(practical[kCascades - 1], 90.0f);
}

TEST(Cascades, EachSliceOfTheViewLiesInsideItsCascade) {
  const CascadeInput in = valley_camera();
  const CascadeSet set = fit_cascades(in);
  const glm::vec3 right = glm::normalize(glm::cross(in.forward, glm::vec3(0, 1, 0)));
  const glm::vec3 up = glm::cross(right, in.forward);
  float near_d = in.near_plane;
  for (const Cascade& c : set.cascades) {
    const float ty = std::tan(in.fov_y_radians / 2), tx = ty * in.aspect;
    for (float d : {near_d, c.split_far})
      for (float sx : {-1.0f, 1.0f})
        for (float sy : {-1.0f, 1.0f}) {
          const glm::vec3 p = in.eye + in.forward * d + right * (sx * tx * d) + up * (sy * ty * d);
          const glm::vec3 q = clip_of(c, p);
          EXPECT_LE(std::abs(q.x), 1.0f);
          EXPECT_LE(std::abs(q.y), 1.0f);
          EXPECT_GE(q.z, 0.0f);  // clip z runs 0..1 (the renderer's clip control)
          EXPECT_LE(q.z, 1.0f);
        }
    EXPECT_NEAR(c.texel_world, 2 * c.radius / float(in.map_size), 1e-6f);
    near_d = c.split_far;
  }
}

TEST(Cascades, AMoveOfLessThanATexelLeavesTheTexelGridWhereItWas) {
  const CascadeInput a = valley_camera();
  CascadeInput b = a;
  b.eye += glm::vec3(0.013f, 0.004f, -0.009f);  // well under a texel of the first cascade
  const CascadeSet sa = fit_cascades(a), sb = fit_cascades(b);
  for (int i = 0; i < kCascades; ++i) {
    const Cascade &ca = sa.cascades[size_t(i)], &cb = sb.cascades[size_t(i)];
    ASSERT_EQ(ca.radius, cb.radius);
    // A world point lands on the same place within its texel in both (the grid moved by whole
    // texels, if at all), so the shadow sampled there is the same.
    for (const glm::vec3 p : {glm::vec3(3, 1, 2), glm::vec3(-7, 0.5f, 11), glm::vec3(12, 2, -6)}) {
      const glm::vec2 ta = (glm::vec2(clip_of(ca, p)) * 0.5f + 0.5f) * float(a.map_size);
      const glm::vec2 tb = (glm::vec2(clip_of(cb, p)) * 0.5f + 0.5f) * float(a.map_size);
      const glm::vec2 d = ta - tb;
      EXPECT_NEAR(d.x, std::round(d.x), 2e-2f) << "cascade " << i;
      EXPECT_NEAR(d.y, std::round(d.y), 2e-2f) << "cascade " << i;
    }
  }
}

TEST(Cascades, AKeptCascadeServesASmallMoveButNotAJumpOrATurnedSun) {
  CascadeInput a = valley_camera();
  a.margin = 1.08f;
  const CascadeSet kept = fit_cascades(a);
  CascadeInput step = a;
  step.eye += glm::vec3(0.05f, 0, 0.05f);
  CascadeInput jump = a;
  jump.eye += glm::vec3(30, 0, 0);
  CascadeInput turned = a;
  turned.light_direction = glm::normalize(glm::vec3(-0.45f, -0.8f, -0.35f));
  for (int i = 0; i < kCascades; ++i) {
    EXPECT_TRUE(cascade_covers(kept.cascades[size_t(i)], fit_cascades(step).cascades[size_t(i)])) << i;
    EXPECT_FALSE(cascade_covers(kept.cascades[size_t(i)], fit_cascades(jump).cascades[size_t(i)])) << i;
    EXPECT_FALSE(cascade_covers(kept.cascades[size_t(i)], fit_cascades(turned).cascades[size_t(i)])) << i;
  }
}
