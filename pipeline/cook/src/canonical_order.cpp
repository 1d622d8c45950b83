// The order a mesh's triangles are processed in (canonical_order.h).
#include "canonical_order.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

namespace meadow::cook {

namespace {

// The order of two vertices by their bytes, as memcmp gives it (negative, zero or positive).
int vertex_order(const std::vector<Vertex>& v, uint32_t a, uint32_t b) {
  return a == b ? 0 : std::memcmp(&v[a], &v[b], sizeof(Vertex));
}

// The order of two triangles' corners compared in turn, each starting at its rotation ra / rb.
int corners_order(const std::vector<Vertex>& v, const uint32_t* a, int ra, const uint32_t* b, int rb) {
  for (int k = 0; k < 3; ++k)
    if (const int c = vertex_order(v, a[(ra + k) % 3], b[(rb + k) % 3])) return c;
  return 0;
}

// Which of a triangle's three rotations is the least, its corners compared in turn (so that
// two equal corners, as in a triangle that welding will drop, still give one answer).
int least_rotation(const std::vector<Vertex>& v, const uint32_t* c) {
  int best = 0;
  for (int r = 1; r < 3; ++r)
    if (corners_order(v, c, r, c, best) < 0) best = r;
  return best;
}

// The triangles' places ordered by their codes (30 bits), each code's in the order given: a
// radix sort, three passes of 10 bits (the same order as sorting (code, place) pairs).
std::vector<uint32_t> sorted_by_code(const std::vector<uint32_t>& codes) {
  const size_t n = codes.size();
  std::vector<uint32_t> order(n), next(n);
  std::iota(order.begin(), order.end(), 0u);
  for (int shift = 0; shift < 30; shift += 10) {
    std::vector<uint32_t> start(1025, 0);
    for (uint32_t c : codes) ++start[((c >> shift) & 0x3ff) + 1];
    for (size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (uint32_t t : order) next[start[(codes[t] >> shift) & 0x3ff]++] = t;
    order.swap(next);
  }
  return order;
}

}  // namespace

void canonical_order(Triangles& in) {
  const size_t n = in.indices.size() / 3;
  if (n < 2) return;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (uint32_t i : in.indices) {
    lo = glm::min(lo, in.vertices[i].position);
    hi = glm::max(hi, in.vertices[i].position);
  }
  // (Positions past 1e30 are not a scene: their extent overflows; everything is then one cell.)
  const glm::vec3 extent = hi - lo;
  const bool boxed = glm::all(glm::lessThan(extent, glm::vec3(1e30f)));
  const glm::vec3 scale = boxed ? 1023.0f / glm::max(extent, glm::vec3(1e-30f)) : glm::vec3(0.0f);
  auto spread = [](uint32_t v) {  // 10 bits to every third of 30
    v &= 0x3ff;
    v = (v | (v << 16)) & 0x030000ff;
    v = (v | (v << 8)) & 0x0300f00f;
    v = (v | (v << 4)) & 0x030c30c3;
    v = (v | (v << 2)) & 0x09249249;
    return v;
  };
  std::vector<uint32_t> codes(n);
  for (size_t t = 0; t < n; ++t) {
    uint32_t* c = &in.indices[3 * t];
    std::rotate(c, c + least_rotation(in.vertices, c), c + 3);
    const glm::vec3 centre = (in.vertices[c[0]].position + in.vertices[c[1]].position + in.vertices[c[2]].position) / 3.0f;
    const glm::uvec3 q = boxed ? glm::uvec3(glm::clamp((centre - lo) * scale, glm::vec3(0.0f), glm::vec3(1023.0f)))
                               : glm::uvec3(0);
    codes[t] = spread(q.x) | (spread(q.y) << 1) | (spread(q.z) << 2);
  }
  // Ordered by Morton code, then each run of one code by its corners: only that second sort
  // decides among neighbours, so the input's place never shows in the result.
  std::vector<uint32_t> order = sorted_by_code(codes);
  auto tri_less = [&](uint32_t a, uint32_t b) {
    return corners_order(in.vertices, &in.indices[3 * size_t(a)], 0, &in.indices[3 * size_t(b)], 0) < 0;
  };
  for (size_t a = 0; a < n;) {
    size_t b = a + 1;
    while (b < n && codes[order[b]] == codes[order[a]]) ++b;
    if (b - a > 1) std::sort(order.begin() + long(a), order.begin() + long(b), tri_less);
    a = b;
  }
  std::vector<uint32_t> sorted(in.indices.size());
  for (size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) sorted[3 * t + k] = in.indices[3 * order[t] + k];
  in.indices = std::move(sorted);
}


}  // namespace meadow::cook
