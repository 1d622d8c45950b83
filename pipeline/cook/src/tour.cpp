// The camera tour, baked into samples at equal arc length (bake_tour in cook.h).
#include <algorithm>

#include "meadow/cook/cook.h"

namespace meadow::cook {

namespace {

glm::vec3 catmull_rom(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2, const glm::vec3& p3, float t) {
  const float t2 = t * t, t3 = t2 * t;
  return 0.5f * ((2.0f * p1) + (-p0 + p2) * t + (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3) * t2 +
                 (-p0 + 3.0f * p1 - 3.0f * p2 + p3) * t3);
}

}  // namespace

// Smooth path through the waypoints (Catmull-Rom), resampled at equal arc length so the
// camera moves at a constant speed.
std::vector<pack::TourSample> bake_tour(const std::vector<WaypointDesc>& wps, float speed, float spacing) {
  std::vector<pack::TourSample> out;
  if (wps.size() < 2) return out;
  struct Dense {
    glm::vec3 p, t;
    float s;
  };
  std::vector<Dense> dense;
  const int steps = 64;
  const size_t n = wps.size();
  auto at = [&](long i) { return wps[size_t(std::clamp<long>(i, 0, long(n) - 1))]; };
  float s = 0;
  for (size_t seg = 0; seg + 1 < n; ++seg) {
    for (int k = (seg == 0 ? 0 : 1); k <= steps; ++k) {
      const float t = float(k) / steps;
      const long i = long(seg);
      glm::vec3 p = catmull_rom(at(i - 1).position, at(i).position, at(i + 1).position, at(i + 2).position, t);
      glm::vec3 tg = catmull_rom(at(i - 1).target, at(i).target, at(i + 1).target, at(i + 2).target, t);
      if (!dense.empty()) s += glm::length(p - dense.back().p);
      dense.push_back({p, tg, s});
    }
  }
  const float total = s;
  size_t j = 0;
  for (float d = 0;; d += spacing) {
    d = std::min(d, total);
    while (j + 1 < dense.size() && dense[j + 1].s < d) ++j;
    const Dense& a = dense[j];
    const Dense& b = dense[std::min(j + 1, dense.size() - 1)];
    const float f = b.s > a.s ? (d - a.s) / (b.s - a.s) : 0.0f;
    pack::TourSample ts{};
    const glm::vec3 p = glm::mix(a.p, b.p, f), tg = glm::mix(a.t, b.t, f);
    for (int c = 0; c < 3; ++c) {
      ts.position[c] = p[c];
      ts.target[c] = tg[c];
    }
    ts.arc_length = d;
    ts.time = d / speed;
    out.push_back(ts);
    if (d >= total) break;
  }
  return out;
}

}  // namespace meadow::cook
