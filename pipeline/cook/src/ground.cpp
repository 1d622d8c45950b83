#include "meadow/cook/ground.h"

#include <algorithm>
#include <cmath>

namespace meadow::cook {

namespace {

// A triangle that counts, in double (sums of large coordinates).
struct Tri {
  glm::dvec3 a, b, c;
  double area2;  // twice the signed area of the x/z projection
};

// The triangles seen from above, and their x/z extent.
struct Footprint {
  std::vector<Tri> tris;
  double lo_x = INFINITY, lo_z = INFINITY, hi_x = -INFINITY, hi_z = -INFINITY;
};

Footprint footprint(std::span<const glm::vec3> positions, std::span<const uint32_t> indices) {
  Footprint f;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    if (indices[t] >= positions.size() || indices[t + 1] >= positions.size() || indices[t + 2] >= positions.size())
      continue;
    const glm::dvec3 a(positions[indices[t]]), b(positions[indices[t + 1]]), c(positions[indices[t + 2]]);
    bool finite = true;
    for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(a[k]) && std::isfinite(b[k]) && std::isfinite(c[k]);
    if (!finite) continue;
    const double area2 = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
    // Edge-on from above, to within a millionth of its size: a wall, not ground.
    const double size2 = std::max({glm::dot(b - a, b - a), glm::dot(c - a, c - a), glm::dot(c - b, c - b)});
    if (!(std::abs(area2) > 1e-6 * size2)) continue;
    f.tris.push_back({a, b, c, area2});
    f.lo_x = std::min({f.lo_x, a.x, b.x, c.x});
    f.hi_x = std::max({f.hi_x, a.x, b.x, c.x});
    f.lo_z = std::min({f.lo_z, a.z, b.z, c.z});
    f.hi_z = std::max({f.hi_z, a.z, b.z, c.z});
  }
  return f;
}

// The grid over the footprint's extent; false when coordinates near the float's limits leave
// no grid that can hold them.
bool plan_grid(const Footprint& f, pack::GroundGrid& g) {
  const uint32_t max_n = pack::kMaxGroundSamples;
  const double ex = f.hi_x - f.lo_x, ez = f.hi_z - f.lo_z;
  const double cell = std::max(double(kMinGroundCell), std::max(ex, ez) / double(max_n - 1));
  // Whole cells over the extent (the last sample on or just past its far edge).
  auto samples = [&](double extent) {
    return uint32_t(std::clamp(std::ceil(extent / cell - 1e-9) + 1.0, 2.0, double(max_n)));
  };
  g.origin[0] = float(f.lo_x);
  g.origin[1] = float(f.lo_z);
  g.cell_size = float(cell);
  g.columns = samples(ex);
  g.rows = samples(ez);
  return std::isfinite(g.cell_size) && std::isfinite(g.origin[0] + g.cell_size * float(g.columns - 1)) &&
         std::isfinite(g.origin[1] + g.cell_size * float(g.rows - 1));
}

// Each triangle writes the samples inside its projection, edges included: those of its box of
// samples (one more each way, as rounding may put a sample on its edge just outside it) whose
// barycentric weights say they lie within a millimetre of it. So a sample on an edge that
// two triangles share, or on the border of the extent, where the grid's float spacing may put
// it a fraction of a millimetre out, is never missed.
void rasterize(const Tri& t, const pack::GroundGrid& g, std::vector<float>& heights) {
  constexpr double kEdge = 1e-3;  // metres
  const double ox = g.origin[0], oz = g.origin[1], cs = g.cell_size;
  auto xz_length = [](const glm::dvec3& p, const glm::dvec3& q) { return std::hypot(q.x - p.x, q.z - p.z); };
  const double tx0 = std::min({t.a.x, t.b.x, t.c.x}), tx1 = std::max({t.a.x, t.b.x, t.c.x});
  const double tz0 = std::min({t.a.z, t.b.z, t.c.z}), tz1 = std::max({t.a.z, t.b.z, t.c.z});
  const long c0 = std::max(0L, long(std::ceil((tx0 - ox) / cs)) - 1);
  const long c1 = std::min(long(g.columns) - 1, long(std::floor((tx1 - ox) / cs)) + 1);
  const long r0 = std::max(0L, long(std::ceil((tz0 - oz) / cs)) - 1);
  const long r1 = std::min(long(g.rows) - 1, long(std::floor((tz1 - oz) / cs)) + 1);
  // A weight of -tol is kEdge metres outside the edge opposite that corner.
  const double area = std::abs(t.area2);
  const double tol_a = kEdge * xz_length(t.b, t.c) / area, tol_b = kEdge * xz_length(t.c, t.a) / area,
               tol_c = kEdge * xz_length(t.a, t.b) / area;
  for (long r = r0; r <= r1; ++r)
    for (long c = c0; c <= c1; ++c) {
      const double x = ox + double(c) * cs, z = oz + double(r) * cs;
      const double wa = ((t.b.x - x) * (t.c.z - z) - (t.c.x - x) * (t.b.z - z)) / t.area2;
      const double wb = ((t.c.x - x) * (t.a.z - z) - (t.a.x - x) * (t.c.z - z)) / t.area2;
      const double wc = 1.0 - wa - wb;
      if (wa < -tol_a || wb < -tol_b || wc < -tol_c) continue;
      // Within the triangle's own heights: a steep one read a millimetre outside is not
      // extrapolated above its top.
      const float h = float(std::clamp(wa * t.a.y + wb * t.b.y + wc * t.c.y, std::min({t.a.y, t.b.y, t.c.y}),
                                       std::max({t.a.y, t.b.y, t.c.y})));
      if (!std::isfinite(h)) continue;
      float& s = heights[size_t(r) * g.columns + size_t(c)];
      s = std::max(s, h);
    }
}

}  // namespace

GroundField bake_ground(std::span<const glm::vec3> positions, std::span<const uint32_t> indices) {
  GroundField out;
  const Footprint f = footprint(positions, indices);
  if (f.tris.empty()) return out;
  pack::GroundGrid& g = out.grid;
  if (!plan_grid(f, g)) return GroundField{};
  out.heights.assign(size_t(g.columns) * g.rows, pack::kNoGround);
  for (const Tri& t : f.tris) rasterize(t, g, out.heights);
  bool any = false;
  g.min_height = INFINITY;
  g.max_height = -INFINITY;
  for (float h : out.heights)
    if (h != pack::kNoGround) {
      any = true;
      g.min_height = std::min(g.min_height, h);
      g.max_height = std::max(g.max_height, h);
    }
  if (!any) g.min_height = g.max_height = 0;
  return out;
}

}  // namespace meadow::cook
