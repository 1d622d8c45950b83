#include "runtime/lamp_shadows.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <vector>

#include "runtime/thinning.h"

namespace meadow::view {

std::array<glm::mat4, 6> lamp_cube_views(const glm::vec3& position, float range) {
  // GL reads a cube map's face +x with s along -z and t along -y (and so on); these views, of
  // the usual right-handed kind, put the same points at the same texels.
  static const glm::vec3 forward[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  static const glm::vec3 up[6] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
  const glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(90.0f), 1.0f, kLampNear, std::max(range, 2 * kLampNear));
  std::array<glm::mat4, 6> views;
  for (int f = 0; f < 6; ++f) views[size_t(f)] = proj * glm::lookAt(position, position + forward[f], up[f]);
  return views;
}

bool in_lamp_range(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& lamp, float range) {
  return distance_to_box(lamp, lo, hi) <= range;
}

bool casting_trees_in_range(std::span<const pack::Instance> instances, std::span<const uint8_t> ranks,
                            const glm::vec3& lamp, float range) {
  for (size_t i = 0; i < instances.size(); ++i) {
    if (i < ranks.size() && ranks[i] > drawn_rank(0, kThinShadowsWhole)) continue;
    if (in_lamp_range(glm::make_vec3(instances[i].bounds.min), glm::make_vec3(instances[i].bounds.max), lamp, range))
      return true;
  }
  return false;
}

namespace {
bool holds(const LampLayer& l, const LampInView& lamp) {
  return l.held && l.position == lamp.position && l.range == lamp.range;
}

// The lamps whose range meets the view, nearest first (by the nearest point of their range),
// kLampShadows at most.
std::vector<int> lamps_seen(std::span<const LampInView> lamps, std::span<const Frustum> views, const glm::vec3& eye) {
  std::vector<std::pair<float, int>> seen;
  for (size_t i = 0; i < lamps.size() && i < size_t(kMaxLamps); ++i) {
    const LampInView& l = lamps[i];
    const glm::vec3 lo = l.position - glm::vec3(l.range), hi = l.position + glm::vec3(l.range);
    if (l.range <= 0 || std::none_of(views.begin(), views.end(), [&](const Frustum& v) { return v.intersects(lo, hi); }))
      continue;
    seen.push_back({std::max(0.0f, glm::length(l.position - eye) - l.range), int(i)});
  }
  std::sort(seen.begin(), seen.end());
  std::vector<int> chosen;
  for (size_t k = 0; k < seen.size() && k < size_t(kLampShadows); ++k) chosen.push_back(seen[k].second);
  return chosen;
}
}  // namespace

LampShadowPlan plan_lamp_shadows(std::span<const LampInView> lamps, std::span<const Frustum> views, const glm::vec3& eye,
                                 std::array<LampLayer, kLampShadows>& layers, uint64_t frame) {
  LampShadowPlan plan;
  // A rig moved by a lamp: its drawing is stale, whether or not the lamp is in view now.
  for (const LampInView& lamp : lamps)
    if (lamp.moved)
      for (LampLayer& l : layers)
        if (holds(l, lamp)) l.drawn = false;
  const std::vector<int> chosen = lamps_seen(lamps, views, eye);
  std::array<bool, kLampShadows> taken{};
  // Lamps that hold a layer keep it; the rest take the layers no chosen lamp holds.
  for (int i : chosen)
    for (int k = 0; k < kLampShadows; ++k)
      if (!taken[size_t(k)] && holds(layers[size_t(k)], lamps[size_t(i)])) {
        plan.layer[size_t(i)] = k;
        taken[size_t(k)] = true;
        break;
      }
  // A new lamp takes a layer nobody holds, else the one whose lamp (out of view now) was drawn
  // longest ago: a lamp that comes back into view soon finds its map still drawn.
  for (int i : chosen) {
    if (plan.layer[size_t(i)] >= 0) continue;
    int pick = -1;
    for (int k = 0; k < kLampShadows; ++k) {
      if (taken[size_t(k)]) continue;
      const LampLayer& l = layers[size_t(k)];
      if (pick < 0 || (!l.held && layers[size_t(pick)].held) ||
          (l.held == layers[size_t(pick)].held && l.drawn_frame < layers[size_t(pick)].drawn_frame))
        pick = k;
    }
    layers[size_t(pick)] = LampLayer{true, lamps[size_t(i)].position, lamps[size_t(i)].range, false, 0};
    plan.layer[size_t(i)] = pick;
    taken[size_t(pick)] = true;
  }
  // Due: undrawn or moved; then the swaying one drawn longest ago.
  int stalest = -1;
  for (int i : chosen) {
    const int k = plan.layer[size_t(i)];
    const LampLayer& l = layers[size_t(k)];
    if (!l.drawn) {
      plan.due[size_t(k)] = true;
    } else if (lamps[size_t(i)].sways && (stalest < 0 || l.drawn_frame < layers[size_t(stalest)].drawn_frame)) {
      stalest = k;
    }
  }
  if (stalest >= 0) plan.due[size_t(stalest)] = true;
  for (int k = 0; k < kLampShadows; ++k)
    if (plan.due[size_t(k)]) {
      layers[size_t(k)].drawn = true;
      layers[size_t(k)].drawn_frame = frame;
    }
  return plan;
}

}  // namespace meadow::view
