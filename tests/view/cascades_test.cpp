// Shadow cascades fitted without GL: practical splits, slices inside their cascades, and stable
// fitting (a camera that moves by less than a texel does not move the shadow map's texels);
// and the schedule: which cascades a frame draws and which casters each takes.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "runtime/cascades.h"
#include "runtime/runtime.h"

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
  EXPECT_NEAR(uniform[0], 0.1f + 89.9f / kCascades, 1e-3f);
  EXPECT_NEAR(logarithmic[0], 0.1f * std::pow(900.0f, 1.0f / kCascades), 1e-3f);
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
    // From the blend band at the previous cascade's end, where the shader starts sampling this one.
    const float sampled_near = &c == &set.cascades[0] ? near_d : near_d * (1.0f - kCascadeBand);
    for (float d : {sampled_near, c.split_far})
      for (float sx : {-1.0f, 1.0f})
        for (float sy : {-1.0f, 1.0f}) {
          const glm::vec3 p = in.eye + in.forward * d + right * (sx * tx * d) + up * (sy * ty * d);
          const glm::vec3 q = clip_of(c, p);
          EXPECT_LE(std::abs(q.x), 1.0f);
          EXPECT_LE(std::abs(q.y), 1.0f);
          EXPECT_GE(q.z, 0.0f);  // clip z runs 0..1 (the renderer's clip control)
          EXPECT_LE(q.z, 1.0f);
        }
    // The map spans the slice's rectangle across the light, whole texels of at most the
    // sphere's square's (they are finer, and need not be square).
    const glm::vec2 span = c.map_hi - c.map_lo;
    EXPECT_NEAR(c.texel_world, std::max(span.x, span.y) / float(in.map_size), 1e-6f);
    EXPECT_LE(c.texel_world, (2 * c.radius + 4 * c.radius / float(in.map_size)) / float(in.map_size));
    EXPECT_LT(std::min(span.x, span.y), 2 * c.radius * 0.9f) << "the rectangle is tighter than the sphere's square";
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
    // A move does not change the map's extents (the slice's rectangle across the light is the
    // same shape wherever the eye is), so its texels keep their size.
    EXPECT_NEAR((ca.map_hi - ca.map_lo).x, (cb.map_hi - cb.map_lo).x, 1e-4f) << "cascade " << i;
    EXPECT_NEAR((ca.map_hi - ca.map_lo).y, (cb.map_hi - cb.map_lo).y, 1e-4f) << "cascade " << i;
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

// A camera looking 30 degrees down with a low sun behind its left shoulder turns by 20 degrees:
// every slice still lies inside its kept map's rectangle across the light, but the turn is more
// than plan_shadows widens a kept cascade's receivers for (casters outside them were never drawn
// into it), so no kept cascade serves.
TEST(Cascades, ATurnPastWhatTheReceiversAllowIsNotCoveredThoughTheRectangleHoldsIt) {
  CascadeInput a = valley_camera();
  a.margin = 1.08f;
  a.shadow_distance = 150;
  const float pitch = glm::radians(-30.0f), az = glm::radians(330.0f), el = glm::radians(20.0f);
  a.forward = glm::vec3(std::cos(pitch), std::sin(pitch), 0);
  a.light_direction = -glm::vec3(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az));
  CascadeInput yawed = a;
  const float t = glm::radians(20.0f);
  yawed.forward = glm::vec3(std::cos(t) * a.forward.x, a.forward.y, std::sin(t) * a.forward.x);
  const CascadeSet kept = fit_cascades(a), fresh = fit_cascades(yawed);
  for (int i = 0; i < kCascades; ++i) {
    const Cascade &k = kept.cascades[size_t(i)], &f = fresh.cascades[size_t(i)];
    ASSERT_TRUE(glm::all(glm::greaterThanEqual(f.slice_lo, k.map_lo)) && glm::all(glm::lessThanEqual(f.slice_hi, k.map_hi)))
        << "cascade " << i << ": the case needs the rectangle to hold the turned slice";
    EXPECT_FALSE(cascade_covers(k, f)) << "cascade " << i;
  }
}

// ---- The schedule (plan_shadows) -----------------------------------------------------------

namespace {

ShadowFrame valley_frame(glm::vec3 eye = {27, 8, -3.5f}, glm::vec3 target = {0, 2, 0}) {
  ShadowFrame f;
  f.eye = eye;
  f.forward = glm::normalize(target - eye);
  f.view = glm::lookAt(eye, target, glm::vec3(0, 1, 0));
  f.fov_y_radians = glm::radians(60.0f);
  f.aspect = 16.0f / 9.0f;
  f.near_plane = 0.1f;
  f.light_direction = glm::normalize(glm::vec3(-0.4f, -0.8f, -0.3f));
  f.scene_min = {-2500, -50, -2500};
  f.scene_max = {2500, 400, 2500};
  return f;
}

}  // namespace

TEST(ShadowSchedule, TheNearCascadeEveryFrameTheFarOnesInTurn) {
  const ShadowFrame f = valley_frame();
  ShadowPlan first = plan_shadows(f, CascadeSet{}, false, 0);
  for (bool d : first.due) EXPECT_TRUE(d) << "nothing drawn yet: every cascade";
  int drawn[kCascades] = {};
  CascadeSet kept = first.cascades;
  for (uint64_t frame = 1; frame <= 6; ++frame) {
    const ShadowPlan p = plan_shadows(f, kept, true, frame);
    EXPECT_TRUE(p.due[0]);
    EXPECT_EQ(int(p.due[1]) + int(p.due[2]) + int(p.due[3]), 1) << "frame " << frame << ": one far cascade a frame";
    for (int k = 0; k < kCascades; ++k) drawn[k] += p.due[size_t(k)];
    kept = p.cascades;
  }
  EXPECT_EQ(drawn[0], 6);
  for (int k = 1; k < kCascades; ++k) EXPECT_EQ(drawn[k], 2) << "cascade " << k << ": every third frame";
}

TEST(ShadowSchedule, AKeptCascadeIsRedrawnWhenTheViewLeavesIt) {
  const ShadowFrame f = valley_frame();
  const CascadeSet kept = plan_shadows(f, CascadeSet{}, false, 0).cascades;
  // Frame 3 draws cascade 1 and keeps 2 and 3; a half-turn leaves cascade 2's rectangle.
  const ShadowPlan still = plan_shadows(f, kept, true, 3);
  EXPECT_FALSE(still.due[2]);
  EXPECT_EQ(still.cascades.cascades[2].view_proj, kept.cascades[2].view_proj) << "kept as drawn";
  const ShadowPlan turned = plan_shadows(valley_frame({27, 8, -3.5f}, {54, 2, -7}), kept, true, 3);
  EXPECT_TRUE(turned.due[2]);
  EXPECT_NE(turned.cascades.cascades[2].view_proj, kept.cascades[2].view_proj);
  // A turned sun, too.
  ShadowFrame dusk = f;
  dusk.light_direction = glm::normalize(glm::vec3(0.8f, -0.3f, 0.1f));
  EXPECT_TRUE(plan_shadows(dusk, kept, true, 3).due[2]);
}

TEST(ShadowSchedule, ACasterOnlyReachesTheCascadesWhoseSliceItsShadowFallsOn) {
  const ShadowFrame f = valley_frame();
  const ShadowPlan p = plan_shadows(f, CascadeSet{}, false, 0);
  auto receives = [&](int k, glm::vec3 at) {
    const glm::vec3 lo = at - glm::vec3(0.5f, 0, 0.5f), hi = at + glm::vec3(0.5f, 10, 0.5f);
    return Frustum::from(p.receivers[size_t(k)])
        .intersects(glm::min(lo, lo + p.caster_sweep), glm::max(hi, hi + p.caster_sweep));
  };
  // A tree 3 m ahead shades the near slice, not the last one; one 120 m ahead the reverse.
  const glm::vec3 near_tree = f.eye + 3.0f * f.forward - glm::vec3(0, 6, 0);
  const glm::vec3 far_tree = f.eye + 120.0f * glm::normalize(glm::vec3(f.forward.x, 0, f.forward.z)) - glm::vec3(0, 8, 0);
  const int last = kCascades - 1;
  EXPECT_TRUE(receives(0, near_tree));
  EXPECT_FALSE(receives(last, near_tree));
  EXPECT_FALSE(receives(0, far_tree));
  EXPECT_TRUE(receives(last, far_tree));
  // The lower the sun, the longer the sweep: a shadow reaches farther.
  ShadowFrame low = f;
  low.light_direction = glm::normalize(glm::vec3(-0.9f, -0.2f, 0.0f));
  EXPECT_GT(glm::length(plan_shadows(low, CascadeSet{}, false, 0).caster_sweep), 2.0f * glm::length(p.caster_sweep));
}

// --shadow-size auto: a GPU's maps do not shrink with the frame (a cascade spans far more than
// the frame shows near the eye); a software renderer's are 1024 at most and follow a small frame.
TEST(Cascades, AutoMapSizeIs2048OnAGpuAtAnyFrameSizeAndFollowsASmallFrameOnASoftwareRenderer) {
  EXPECT_EQ(auto_shadow_size(false, 640, 360), 2048);
  EXPECT_EQ(auto_shadow_size(false, 160, 90), 2048);
  EXPECT_EQ(auto_shadow_size(false, 3840, 2160), 2048);
  EXPECT_EQ(auto_shadow_size(true, 1920, 1080), 1024);
  EXPECT_EQ(auto_shadow_size(true, 640, 360), 1024);
  EXPECT_EQ(auto_shadow_size(true, 480, 270), 512);
  EXPECT_EQ(auto_shadow_size(true, 90, 512), 512);
  EXPECT_EQ(auto_shadow_size(true, 160, 90), 256);
  EXPECT_EQ(auto_shadow_size(true, 1, 1), 256);
}
