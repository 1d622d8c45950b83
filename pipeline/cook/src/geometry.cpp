#include "meadow/cook/geometry.h"

#include "builder.h"
#include "canonical_order.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <meshoptimizer.h>
#include <numeric>
#include <optional>
#include <thread>

namespace meadow::cook {

namespace {

// The vertex cache every ACMR figure is measured with: a 16-entry FIFO.
constexpr unsigned kCacheSize = 16;

// Bits that keep a quantization step at or below `step` over `extent`, between lo and 16.
// Fewer bits leave the high bits of each 16-bit value nearly constant from vertex to vertex,
// which the meshopt vertex codec (byte-wise deltas) stores almost for free.
int bits_for(float extent, float step, int lo) {
  int bits = lo;
  while (bits < 16 && extent / float((1 << bits) - 1) > step) ++bits;
  return bits;
}

// std::lround's result (halves away from zero) without its library call, which every stored
// attribute of every vertex pays twice: below 2^23 a float's difference from its truncation is
// exact. (Checked against std::lround for every float within 65536.)
long round_half_away(float x) {
  if (!(std::abs(x) < 8388608.0f)) return std::lround(x);
  const long t = long(x);
  const float f = x - float(t);
  return t + (f >= 0.5f) - (f <= -0.5f);
}

// A value in [0, 1] on the low `bits` bits of a 16-bit unorm.
uint16_t quantize(float t, int bits) {
  const uint32_t maxq = (1u << bits) - 1;
  return uint16_t(round_half_away(std::clamp(t, 0.0f, 1.0f) * float(maxq)));
}

// The scale that turns a `bits`-bit value stored by quantize(), read as a unorm16, back into
// `extent`: the decode is always offset + scale * q / 65535.
float dequant_scale(float extent, int bits) { return extent * 65535.0f / float((1u << bits) - 1); }

void compute_normals(std::vector<Vertex>& v, const std::vector<uint32_t>& idx) {
  if (v.empty()) return;
  // Weld by position only, so faces that share a corner share its normal.
  std::vector<uint32_t> remap(v.size());
  const meshopt_Stream positions = {&v[0].position, sizeof(glm::vec3), sizeof(Vertex)};
  meshopt_generateVertexRemapMulti(remap.data(), idx.data(), idx.size(), v.size(), &positions, 1);
  std::vector<glm::vec3> acc(v.size(), glm::vec3(0));
  for (size_t t = 0; t + 2 < idx.size(); t += 3) {
    const glm::vec3 &a = v[idx[t]].position, &b = v[idx[t + 1]].position, &c = v[idx[t + 2]].position;
    glm::vec3 n = glm::cross(b - a, c - a);  // length = twice the area: area weighting
    for (int k = 0; k < 3; ++k) acc[remap[idx[t + k]]] += n;
  }
  for (size_t i = 0; i < v.size(); ++i) {
    if (remap[i] == ~0u) {  // no triangle uses it (it is dropped later)
      v[i].normal = glm::vec3(0, 1, 0);
      continue;
    }
    glm::vec3 n = acc[remap[i]];
    float len = glm::length(n);
    v[i].normal = len > 1e-20f ? n / len : glm::vec3(0, 1, 0);
  }
}

// A mesh's vertex cache and overdraw figures (in the *_after fields).
MeshStats analyze(const std::vector<uint32_t>& idx, const std::vector<Vertex>& v) {
  MeshStats s;
  if (idx.empty()) return s;
  auto vc = meshopt_analyzeVertexCache(idx.data(), idx.size(), v.size(), kCacheSize, 0, 0);
  s.acmr_after = vc.acmr;
  s.atvr_after = vc.atvr;
  s.overdraw_after = meshopt_analyzeOverdraw(idx.data(), idx.size(), &v[0].position.x, v.size(), sizeof(Vertex)).overdraw;
  return s;
}


int8_t snorm8(float x) { return int8_t(round_half_away(std::clamp(x, -1.0f, 1.0f) * 127.0f)); }

void oct_encode(glm::vec3 n, int8_t out[2]) {
  n /= (std::abs(n.x) + std::abs(n.y) + std::abs(n.z) + 1e-20f);
  glm::vec2 e(n.x, n.y);
  if (n.z < 0) {
    e = glm::vec2((1.0f - std::abs(n.y)) * (n.x >= 0 ? 1.0f : -1.0f),
                  (1.0f - std::abs(n.x)) * (n.y >= 0 ? 1.0f : -1.0f));
  }
  out[0] = snorm8(e.x);
  out[1] = snorm8(e.y);
}

glm::vec3 oct_decode(const int8_t e[2]) {
  glm::vec2 f(std::max(float(e[0]) / 127.0f, -1.0f), std::max(float(e[1]) / 127.0f, -1.0f));
  glm::vec3 n(f.x, f.y, 1.0f - std::abs(f.x) - std::abs(f.y));
  if (n.z < 0) {
    n.x = (1.0f - std::abs(f.y)) * (f.x >= 0 ? 1.0f : -1.0f);
    n.y = (1.0f - std::abs(f.x)) * (f.y >= 0 ? 1.0f : -1.0f);
  }
  return glm::normalize(n);
}

// Moves every attribute onto the grid write_geometry() will store it on, so that welding
// merges vertices that would be stored identically and the optimizers see the final mesh.
void snap_to_storage(std::vector<Vertex>& verts, float max_step, bool world_grid) {
  if (verts.empty()) return;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  glm::vec2 uvlo(INFINITY), uvhi(-INFINITY);
  for (const Vertex& v : verts) {
    lo = glm::min(lo, v.position);
    hi = glm::max(hi, v.position);
    uvlo = glm::min(uvlo, v.uv);
    uvhi = glm::max(uvhi, v.uv);
  }
  const glm::vec3 ext = hi - lo;
  const glm::vec2 uvext = uvhi - uvlo;
  const float max_ext = std::max({ext.x, ext.y, ext.z});
  const bool quantized = max_ext / 65535.0f <= max_step;
  const int pbits = bits_for(max_ext, max_step, 14);
  const int ubits = bits_for(std::max(uvext.x, uvext.y), 1.0f / 2048.0f, 10);
  const float pmax = float((1u << pbits) - 1), umax = float((1u << ubits) - 1);
  for (Vertex& v : verts) {
    if (world_grid)
      v.position = glm::round(v.position / max_step) * max_step;
    else if (quantized)
      for (int c = 0; c < 3; ++c)
        if (ext[c] > 0) v.position[c] = lo[c] + ext[c] * float(quantize((v.position[c] - lo[c]) / ext[c], pbits)) / pmax;
    for (int c = 0; c < 2; ++c)
      if (uvext[c] > 0) v.uv[c] = uvlo[c] + uvext[c] * float(quantize((v.uv[c] - uvlo[c]) / uvext[c], ubits)) / umax;
    int8_t n[2];
    oct_encode(v.normal, n);
    v.normal = oct_decode(n);
  }
}

}  // namespace

void MeshStats::accumulate(const MeshStats& o) {
  const double a = double(triangles), b = double(o.triangles), t = a + b;
  if (t > 0) {
    acmr_before = (acmr_before * a + o.acmr_before * b) / t;
    acmr_after = (acmr_after * a + o.acmr_after * b) / t;
    overdraw_before = (overdraw_before * a + o.overdraw_before * b) / t;
    overdraw_after = (overdraw_after * a + o.overdraw_after * b) / t;
  }
  const double va = double(vertices), vb = double(o.vertices), vt = va + vb;
  if (vt > 0) {
    atvr_before = (atvr_before * va + o.atvr_before * vb) / vt;
    atvr_after = (atvr_after * va + o.atvr_after * vb) / vt;
  }
  corners += o.corners;
  vertices += o.vertices;
  triangles += o.triangles;
}

namespace {

// Non-finite data would poison every analyzer (and the normals computed from it): triangles
// with such a corner are dropped. Returns how many.
uint64_t drop_non_finite(Triangles& in) {
  uint64_t dropped = 0;
  size_t w = 0;
  for (size_t t = 0; t + 2 < in.indices.size(); t += 3) {
    bool finite = true;
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = in.vertices[in.indices[t + k]].position;
      finite &= std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    }
    if (!finite) {
      ++dropped;
      continue;
    }
    for (int k = 0; k < 3; ++k) in.indices[w++] = in.indices[t + k];
  }
  in.indices.resize(w);
  return dropped;
}

// Normals where the source has none, and every attribute finite and normalized.
void clean_attributes(Triangles& in) {
  if (!in.has_normals) compute_normals(in.vertices, in.indices);
  for (Vertex& v : in.vertices) {
    if (!std::isfinite(v.position.x + v.position.y + v.position.z)) v.position = glm::vec3(0);
    if (!std::isfinite(v.normal.x + v.normal.y + v.normal.z) || glm::dot(v.normal, v.normal) < 1e-20f)
      v.normal = glm::vec3(0, 1, 0);
    v.normal = glm::normalize(v.normal);
    if (!std::isfinite(v.uv.x + v.uv.y)) v.uv = glm::vec2(0);
  }
}

// Equal vertices welded into `out.vertices`; the indices into them, without the triangles
// welding made degenerate (two equal corners: they cost and show nothing).
std::vector<uint32_t> weld(const Triangles& in, ProcessedMesh& out) {
  std::vector<uint32_t> remap(in.vertices.size());
  const size_t unique = meshopt_generateVertexRemap(remap.data(), in.indices.data(), in.indices.size(),
                                                    in.vertices.data(), in.vertices.size(), sizeof(Vertex));
  out.vertices.resize(unique);
  meshopt_remapVertexBuffer(out.vertices.data(), in.vertices.data(), in.vertices.size(), sizeof(Vertex), remap.data());
  std::vector<uint32_t> idx(in.indices.size());
  meshopt_remapIndexBuffer(idx.data(), in.indices.data(), in.indices.size(), remap.data());
  size_t w = 0;
  for (size_t t = 0; t + 2 < idx.size(); t += 3)
    if (idx[t] != idx[t + 1] && idx[t + 1] != idx[t + 2] && idx[t] != idx[t + 2]) {
      idx[w++] = idx[t];
      idx[w++] = idx[t + 1];
      idx[w++] = idx[t + 2];
    }
  idx.resize(w);
  return idx;
}

// An order and its vertex cache figures.
struct Candidate {
  std::vector<uint32_t> indices;
  meshopt_VertexCacheStatistics stats{};
};

Candidate analyzed(std::vector<uint32_t> indices, size_t vertex_count) {
  Candidate c;
  c.stats = meshopt_analyzeVertexCache(indices.data(), indices.size(), vertex_count, kCacheSize, 0, 0);
  c.indices = std::move(indices);
  return c;
}

// One vertex cache order: meshopt's general one, or Tipsify's for a 16-entry FIFO.
std::vector<uint32_t> cache_order(const std::vector<uint32_t>& idx, size_t vertex_count, bool fifo) {
  std::vector<uint32_t> order(idx.size());
  if (fifo) meshopt_optimizeVertexCacheFifo(order.data(), idx.data(), idx.size(), vertex_count, kCacheSize);
  else meshopt_optimizeVertexCache(order.data(), idx.data(), idx.size(), vertex_count);
  return order;
}

// A cache order through the overdraw optimizer (which keeps its ACMR within the threshold).
Candidate overdraw_order(const std::vector<uint32_t>& cache, const std::vector<Vertex>& vertices,
                         float overdraw_threshold) {
  std::vector<uint32_t> order(cache.size());
  meshopt_optimizeOverdraw(order.data(), cache.data(), cache.size(), &vertices[0].position.x, vertices.size(),
                           sizeof(Vertex), overdraw_threshold);
  return analyzed(std::move(order), vertices.size());
}

// Two vertex cache orders: meshopt's general one, and Tipsify's for a 16-entry FIFO, the
// cache the figures are measured with. The general one goes through the overdraw optimizer,
// the FIFO one too unless it is taken to lose already (below), and the one that keeps the
// lower ACMR is kept (the general one on a tie). Neither wins everywhere: the FIFO order is
// better on the grid-like terrain, the general one on most models. `stats` gets the kept
// order's figures (the fetch order that follows renumbers the vertices, which changes no cache
// hit).
//
// A FIFO order whose ACMR is already no lower than the general one's after the overdraw
// optimizer is taken to lose, and skips the optimizer (366 of the 418 meshes of the default
// scene and 2CylinderEngine). A rule of thumb, not a proof: the optimizer reorders whole
// clusters and can lower an order's ACMR (it did 20 times over those meshes, never by enough to
// change the choice, so their packs are what optimizing both made); another model's pack may
// differ from that, though never between runs or --jobs. With `parallel`, the FIFO order is
// made on a thread of its own meanwhile: for the mesh that bounds the whole optimize stage (a
// model's largest), the other threads have finished the smaller meshes by then.
std::vector<uint32_t> best_order(const std::vector<uint32_t>& idx, const std::vector<Vertex>& vertices,
                                 float overdraw_threshold, bool parallel, meshopt_VertexCacheStatistics& stats,
                                 bool& fifo_kept) {
  const size_t nv = vertices.size();
  Candidate fifo;
  std::exception_ptr thrown;  // what the thread threw (out of memory), rethrown after it ended
  auto make_fifo = [&] {
    try {
      fifo = analyzed(cache_order(idx, nv, true), nv);
    } catch (...) {
      thrown = std::current_exception();
    }
  };
  std::jthread fifo_thread;  // joined when it goes, also if the general order throws
  if (parallel) fifo_thread = std::jthread(make_fifo);
  Candidate general = overdraw_order(cache_order(idx, nv, false), vertices, overdraw_threshold);
  if (fifo_thread.joinable()) fifo_thread.join();
  else make_fifo();
  if (thrown) std::rethrow_exception(thrown);
  if (fifo.stats.acmr < general.stats.acmr) fifo = overdraw_order(fifo.indices, vertices, overdraw_threshold);
  fifo_kept = fifo.stats.acmr < general.stats.acmr;
  stats = fifo_kept ? fifo.stats : general.stats;
  return fifo_kept ? std::move(fifo.indices) : std::move(general.indices);
}

}  // namespace

ProcessedMesh process_mesh(Triangles in, const ProcessOptions& options) {
  ProcessedMesh out;
  out.stats.corners = in.vertices.size();
  out.stats.dropped_triangles = drop_non_finite(in);
  canonical_order(in);
  clean_attributes(in);
  if (options.position_step > 0) snap_to_storage(in.vertices, options.position_step, options.world_grid);
  std::vector<uint32_t> idx = weld(in, out);
  if (idx.empty()) {
    out.vertices.clear();
    return out;
  }
  // The figures before optimizing are only the report's.
  if (options.measure_report) {
    const MeshStats before = analyze(idx, out.vertices);
    out.stats.acmr_before = before.acmr_after;
    out.stats.atvr_before = before.atvr_after;
    out.stats.overdraw_before = before.overdraw_after;
  }
  meshopt_VertexCacheStatistics cache{};
  idx = best_order(idx, out.vertices, options.overdraw_threshold, options.parallel_orders, cache, out.fifo_order);
  std::vector<Vertex> fetched(out.vertices.size());
  const size_t used = meshopt_optimizeVertexFetch(fetched.data(), idx.data(), idx.size(), out.vertices.data(),
                                                  out.vertices.size(), sizeof(Vertex));
  fetched.resize(used);  // vertices no triangle uses are dropped
  out.vertices = std::move(fetched);
  out.indices = std::move(idx);

  out.stats.vertices = out.vertices.size();
  out.stats.triangles = out.indices.size() / 3;
  // As meshopt_analyzeVertexCache would give them for the fetched vertices.
  out.stats.acmr_after = cache.acmr;
  out.stats.atvr_after = float(cache.vertices_transformed) / float(used);
  if (options.measure_report)
    out.stats.overdraw_after = meshopt_analyzeOverdraw(out.indices.data(), out.indices.size(), &out.vertices[0].position.x,
                                                       out.vertices.size(), sizeof(Vertex)).overdraw;
  return out;
}

std::vector<ProcessedMesh> split_mesh(ProcessedMesh mesh, size_t max_vertices) {
  if (mesh.vertices.size() <= max_vertices) {
    std::vector<ProcessedMesh> whole;
    whole.push_back(std::move(mesh));
    return whole;
  }
  std::vector<ProcessedMesh> pieces;
  std::vector<uint32_t> local(mesh.vertices.size(), UINT32_MAX);
  std::vector<uint32_t> touched;
  ProcessedMesh cur;
  auto flush = [&] {
    if (cur.indices.empty()) return;
    cur.stats = mesh.stats;
    cur.stats.vertices = cur.vertices.size();
    cur.stats.triangles = cur.indices.size() / 3;
    pieces.push_back(std::move(cur));
    cur = {};
    for (uint32_t t : touched) local[t] = UINT32_MAX;
    touched.clear();
  };
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    int fresh = 0;
    for (int k = 0; k < 3; ++k) fresh += local[mesh.indices[t + k]] == UINT32_MAX;
    if (cur.vertices.size() + size_t(fresh) > max_vertices) flush();
    for (int k = 0; k < 3; ++k) {
      uint32_t g = mesh.indices[t + k];
      if (local[g] == UINT32_MAX) {
        local[g] = uint32_t(cur.vertices.size());
        cur.vertices.push_back(mesh.vertices[g]);
        touched.push_back(g);
      }
      cur.indices.push_back(local[g]);
    }
  }
  flush();
  return pieces;
}

Lod simplify_lod(const ProcessedMesh& mesh, float target_ratio, float max_error) {
  Lod lod;
  const size_t target = std::max<size_t>(3, size_t(double(mesh.indices.size()) * target_ratio) / 3 * 3);
  std::vector<uint32_t> dst(mesh.indices.size());
  float err = 0;
  size_t n = meshopt_simplify(dst.data(), mesh.indices.data(), mesh.indices.size(), &mesh.vertices[0].position.x,
                              mesh.vertices.size(), sizeof(Vertex), target, max_error, 0, &err);
  // Separate cards and other open pieces barely simplify with edge collapses; the sloppy
  // simplifier merges them, under the same error bound.
  if (n > target + target / 4) {
    std::vector<uint32_t> sloppy(mesh.indices.size());
    float serr = 0;
    size_t m = meshopt_simplifySloppy(sloppy.data(), mesh.indices.data(), mesh.indices.size(),
                                      &mesh.vertices[0].position.x, mesh.vertices.size(), sizeof(Vertex), target,
                                      max_error, &serr);
    if (m >= 3 && m < n && serr <= max_error) {
      dst.swap(sloppy);
      n = m;
      err = serr;
      lod.sloppy = true;
    }
  }
  dst.resize(n);
  if (!dst.empty()) {
    std::vector<uint32_t> opt(dst.size());
    meshopt_optimizeVertexCache(opt.data(), dst.data(), dst.size(), mesh.vertices.size());
    dst.swap(opt);
  }
  lod.indices = std::move(dst);
  lod.error = err;
  return lod;
}

namespace {

// One write_geometry: every group's quantization range, its vertices encoded and welded once
// more, its LODs' indices appended, then the batches and meshes that name them.
class GeometryWriter {
 public:
  GeometryWriter(pack::PackBuilder& pack, std::vector<BatchGroup> groups, const std::vector<std::string>& mesh_names,
                 float max_step, unsigned jobs)
      : pack_(pack), groups_(std::move(groups)), mesh_names_(mesh_names), max_step_(max_step), jobs_(jobs) {}

  GeometryStats write(bool compress) {
    // Batches are ordered mesh by mesh, then LOD by LOD, as the Meshes table requires.
    std::stable_sort(groups_.begin(), groups_.end(),
                     [](const BatchGroup& a, const BatchGroup& b) { return a.mesh < b.mesh; });
    plan_ranges();
    stats_.quantized_positions = !floats_;
    layout_ = vertex_layout(floats_);
    pack_.add_row(layout_);
    encode_groups();
    make_batches();
    write_chunks(compress);
    return stats_;
  }

 private:
  struct Bounds {
    glm::vec3 lo{INFINITY}, hi{-INFINITY};  // the range positions are quantized over
    glm::vec2 uvlo{INFINITY}, uvhi{-INFINITY};
    glm::vec3 tight_lo{0}, tight_hi{0};  // the positions' own box, for culling
  };
  // A group's vertices as stored, and its LOD 0's vertex cache figures.
  struct Encoded {
    std::vector<uint8_t> bytes;
    size_t count = 0;
    meshopt_VertexCacheStatistics cache{};
  };
  // A LOD's indices in the index chunk, before batches are sorted.
  struct Pending {
    size_t group;
    uint32_t lod;
    uint32_t first_index, count, base_vertex;
  };

  // Each group's quantization range and bits; whether any group needs float positions.
  void plan_ranges() {
    bounds_.resize(groups_.size());
    pos_bits_.assign(groups_.size(), 16);
    uv_bits_.assign(groups_.size(), 16);
    for (size_t g = 0; g < groups_.size(); ++g) {
      const BatchGroup& grp = groups_[g];
      Bounds& b = bounds_[g];
      for (const Vertex& v : grp.vertices) {
        b.lo = glm::min(b.lo, v.position);
        b.hi = glm::max(b.hi, v.position);
        b.uvlo = glm::min(b.uvlo, v.uv);
        b.uvhi = glm::max(b.uvhi, v.uv);
      }
      if (grp.vertices.empty()) b = Bounds{glm::vec3(0), glm::vec3(0), glm::vec2(0), glm::vec2(0)};
      b.tight_lo = b.lo;
      b.tight_hi = b.hi;
      const float step = grp.position_step > 0 ? grp.position_step : max_step_;
      if (grp.world_grid && !grp.vertices.empty()) {
        // The box's corners on the world's grid, and (below) a range that is a whole number of
        // steps: every stored position is then exactly offset + q * step, whatever the batch.
        b.lo = glm::floor(b.lo / step) * step;
        b.hi = glm::ceil(b.hi / step) * step;
      }
      glm::vec3 ext = b.hi - b.lo;
      const float max_ext = std::max({ext.x, ext.y, ext.z});
      if (max_ext / 65535.0f > step) floats_ = true;
      pos_bits_[g] = bits_for(max_ext, step, 14);
      if (grp.world_grid && !grp.vertices.empty()) b.hi = b.lo + step * float((1u << pos_bits_[g]) - 1);
      // Half a texel of a 1024-texel texture across the UV range.
      const glm::vec2 uvext = b.uvhi - b.uvlo;
      uv_bits_[g] = bits_for(std::max(uvext.x, uvext.y), 1.0f / 2048.0f, 10);
      if (grp.vertices.size() > 65536) stats_.index32 = true;
      total_vertices_ += grp.vertices.size();
    }
  }

  static pack::VertexLayout vertex_layout(bool floats) {
    using pack::AttributeFormat, pack::Semantic;
    pack::VertexLayout layout{};
    layout.attribute_count = 3;
    if (floats) {
      layout.stride = 20;
      layout.attributes[0] = {uint8_t(Semantic::Position), uint8_t(AttributeFormat::Float32x3), 0};
      layout.attributes[1] = {uint8_t(Semantic::Normal), uint8_t(AttributeFormat::Snorm8x4), 12};
      layout.attributes[2] = {uint8_t(Semantic::TexCoord0), uint8_t(AttributeFormat::Unorm16x2), 16};
    } else {
      layout.stride = 16;
      layout.attributes[0] = {uint8_t(Semantic::Position), uint8_t(AttributeFormat::Unorm16x4), 0};
      layout.attributes[1] = {uint8_t(Semantic::Normal), uint8_t(AttributeFormat::Snorm8x4), 8};
      layout.attributes[2] = {uint8_t(Semantic::TexCoord0), uint8_t(AttributeFormat::Unorm16x2), 12};
    }
    return layout;
  }

  // Group g's vertices in the layout's bytes.
  std::vector<uint8_t> encode_vertices(size_t g) const {
    const BatchGroup& grp = groups_[g];
    const Bounds& b = bounds_[g];
    const glm::vec3 ext = b.hi - b.lo;
    const glm::vec2 uvext = b.uvhi - b.uvlo;
    std::vector<uint8_t> q(grp.vertices.size() * layout_.stride, 0);
    for (size_t i = 0; i < grp.vertices.size(); ++i) {
      const Vertex& v = grp.vertices[i];
      uint8_t* dst = q.data() + i * layout_.stride;
      size_t o = 0;
      if (floats_) {
        std::memcpy(dst, &v.position, 12);
        o = 12;
      } else {
        uint16_t p[4] = {0, 0, 0, 0};
        for (int c = 0; c < 3; ++c) p[c] = ext[c] > 0 ? quantize((v.position[c] - b.lo[c]) / ext[c], pos_bits_[g]) : 0;
        std::memcpy(dst, p, 8);
        o = 8;
      }
      int8_t n[4] = {0, 0, 0, 0};
      oct_encode(v.normal, n);
      std::memcpy(dst + o, n, 4);
      uint16_t uv[2];
      for (int c = 0; c < 2; ++c) uv[c] = uvext[c] > 0 ? quantize((v.uv[c] - b.uvlo[c]) / uvext[c], uv_bits_[g]) : 0;
      std::memcpy(dst + o + 4, uv, 4);
    }
    return q;
  }

  // Vertices that quantize to the same bytes are one vertex: weld again, keeping the fetch
  // order (the remap numbers vertices in order of first use by LOD 0). Returns the count left.
  size_t weld(BatchGroup& grp, std::vector<uint8_t>& q) const {
    size_t count = grp.vertices.size();
    if (grp.lods.empty() || grp.lods[0].indices.empty()) return count;
    const auto& base = grp.lods[0].indices;
    std::vector<uint32_t> remap(count);
    const size_t unique =
        meshopt_generateVertexRemap(remap.data(), base.data(), base.size(), q.data(), count, layout_.stride);
    if (unique < count) {
      std::vector<uint8_t> welded(unique * layout_.stride);
      meshopt_remapVertexBuffer(welded.data(), q.data(), count, layout_.stride, remap.data());
      q.swap(welded);
      for (Lod& lod : grp.lods)
        meshopt_remapIndexBuffer(lod.indices.data(), lod.indices.data(), lod.indices.size(), remap.data());
      count = unique;
    }
    return count;
  }

  // Group g's vertices in the layout's bytes, welded, and its LOD 0's figures. Groups are
  // independent: each may be encoded on a thread of its own.
  Encoded encode_group(size_t g) {
    BatchGroup& grp = groups_[g];
    Encoded e;
    e.bytes = encode_vertices(g);
    e.count = weld(grp, e.bytes);
    if (!grp.lods.empty() && !grp.lods[0].indices.empty()) {
      const auto& base = grp.lods[0].indices;
      e.cache = meshopt_analyzeVertexCache(base.data(), base.size(), e.count, kCacheSize, 0, 0);
    }
    return e;
  }

  // Every group encoded (on up to jobs_ threads), then, in group order, its vertices into the
  // vertex bytes, its LODs into the indices and its figures into the sums.
  void encode_groups() {
    std::vector<Encoded> encoded(groups_.size());
    parallel_for(groups_.size(), jobs_, [&](size_t g) { encoded[g] = encode_group(g); });
    vbytes_.reserve(total_vertices_ * layout_.stride);
    for (size_t g = 0; g < groups_.size(); ++g) {
      const BatchGroup& grp = groups_[g];
      const Encoded& e = encoded[g];
      if (!grp.lods.empty() && !grp.lods[0].indices.empty()) {
        const double triangles = double(grp.lods[0].indices.size() / 3);
        acmr_sum_ += e.cache.acmr * triangles;
        atvr_sum_ += e.cache.atvr * double(e.count);
        tri_sum_ += triangles;
        vert_sum_ += double(e.count);
      }
      vbytes_.insert(vbytes_.end(), e.bytes.begin(), e.bytes.end());
      for (uint32_t l = 0; l < grp.lods.size(); ++l) {
        if (grp.lods[l].indices.empty()) continue;  // a far form has no LOD 0; nothing to draw there
        pending_.push_back({g, l, uint32_t(indices_.size()), uint32_t(grp.lods[l].indices.size()), uint32_t(vcursor_)});
        indices_.insert(indices_.end(), grp.lods[l].indices.begin(), grp.lods[l].indices.end());
      }
      vcursor_ += e.count;
    }
  }

  pack::Batch batch_of(const Pending& p) const {
    const BatchGroup& grp = groups_[p.group];
    const Bounds& b = bounds_[p.group];
    pack::Batch batch{};
    batch.first_index = p.first_index;
    batch.index_count = p.count;
    batch.base_vertex = p.base_vertex;
    batch.material = grp.material;
    batch.lod = p.lod;
    batch.lod_error = grp.lods[p.lod].error;
    for (int c = 0; c < 3; ++c) {
      batch.bounds.min[c] = b.tight_lo[c];
      batch.bounds.max[c] = b.tight_hi[c];
      batch.quant_offset[c] = floats_ ? 0.0f : b.lo[c];
      batch.quant_scale[c] = floats_ ? 1.0f : dequant_scale(b.hi[c] - b.lo[c], pos_bits_[p.group]);
    }
    for (int c = 0; c < 2; ++c) {
      batch.uv_offset[c] = b.uvlo[c];
      batch.uv_scale[c] = dequant_scale(b.uvhi[c] - b.uvlo[c], uv_bits_[p.group]);
    }
    return batch;
  }

  // The batches, within a mesh LOD ascending and groups in order, and the meshes' rows.
  void make_batches() {
    std::stable_sort(pending_.begin(), pending_.end(), [&](const Pending& x, const Pending& y) {
      const uint32_t mx = groups_[x.group].mesh, my = groups_[y.group].mesh;
      return mx != my ? mx < my : x.lod < y.lod;
    });
    meshes_.resize(mesh_names_.size());
    for (size_t m = 0; m < mesh_names_.size(); ++m) {
      meshes_[m].name = pack_.add_string(mesh_names_[m]);
      meshes_[m].first_batch = UINT32_MAX;
      meshes_[m].bounds = {{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    }
    for (const Pending& p : pending_) {
      const Bounds& b = bounds_[p.group];
      pack::Mesh& m = meshes_[groups_[p.group].mesh];
      if (m.first_batch == UINT32_MAX) m.first_batch = uint32_t(batches_.size());
      m.batch_count++;
      m.lod_count = std::max<uint32_t>(m.lod_count, p.lod + 1);
      for (int c = 0; c < 3; ++c) {
        m.bounds.min[c] = std::min(m.bounds.min[c], b.tight_lo[c]);
        m.bounds.max[c] = std::max(m.bounds.max[c], b.tight_hi[c]);
      }
      batches_.push_back(batch_of(p));
      stats_.triangles += p.lod == 0 ? p.count / 3 : 0;
    }
  }

  void write_chunks(bool compress) {
    using pack::Codec;
    const Codec vcodec = compress ? Codec::MeshoptVertex : Codec::Raw;
    const Codec icodec = compress ? Codec::MeshoptIndex : Codec::Raw;
    // Indices are relative to each batch's base vertex; the chunk-level check is against the
    // whole vertex chunk, which relative indices always satisfy. With two jobs or more they are
    // encoded on a thread of their own while the vertices are encoded here.
    std::optional<pack::Result<pack::EncodedIndices>> encoded;
    auto encode_indices = [&] { encoded = pack::encode_indices(indices_, stats_.index32 ? 4 : 2, vcursor_, icodec); };
    std::thread indices_thread;
    if (jobs_ > 1) indices_thread = std::thread(encode_indices);
    const uint32_t vchunk = pack_.add_vertices(vbytes_, layout_.stride, 0, vcodec).value();
    if (indices_thread.joinable()) indices_thread.join();
    else encode_indices();
    const uint32_t ichunk = pack_.add_indices(std::move(encoded->value()), vchunk).value();
    for (pack::Batch& b : batches_) b.index_chunk = ichunk;
    pack_.add_table<pack::Batch>(batches_);
    for (pack::Mesh& m : meshes_)
      if (m.first_batch == UINT32_MAX) {  // a mesh with no triangles: an empty box at the origin
        m.first_batch = 0;
        m.lod_count = 1;
        m.bounds = {{0, 0, 0}, {0, 0, 0}};
      }
    pack_.add_table<pack::Mesh>(meshes_);
    stats_.vertex_bytes = pack_.entry(vchunk).stored_size;
    stats_.index_bytes = pack_.entry(ichunk).stored_size;
    stats_.vertices = vcursor_;
    stats_.acmr = tri_sum_ > 0 ? acmr_sum_ / tri_sum_ : 0;
    stats_.atvr = vert_sum_ > 0 ? atvr_sum_ / vert_sum_ : 0;
    stats_.batches = batches_.size();
  }

  pack::PackBuilder& pack_;
  std::vector<BatchGroup> groups_;
  const std::vector<std::string>& mesh_names_;
  const float max_step_;
  const unsigned jobs_;
  GeometryStats stats_;
  std::vector<Bounds> bounds_;
  std::vector<int> pos_bits_, uv_bits_;
  bool floats_ = false;
  size_t total_vertices_ = 0;
  pack::VertexLayout layout_{};
  std::vector<uint8_t> vbytes_;
  std::vector<uint32_t> indices_;
  std::vector<Pending> pending_;
  size_t vcursor_ = 0;
  double acmr_sum_ = 0, atvr_sum_ = 0, tri_sum_ = 0, vert_sum_ = 0;
  std::vector<pack::Batch> batches_;
  std::vector<pack::Mesh> meshes_;
};

}  // namespace

GeometryStats write_geometry(pack::PackBuilder& pack, std::vector<BatchGroup> groups,
                             const std::vector<std::string>& mesh_names, bool compress, unsigned jobs,
                             float max_step) {
  return GeometryWriter(pack, std::move(groups), mesh_names, max_step, jobs).write(compress);
}

}  // namespace meadow::cook
