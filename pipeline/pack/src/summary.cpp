#include <algorithm>
#include <map>
#include <tuple>

#include "meadow/pack/reader.h"

namespace meadow::pack {

PackSummary summarize(const Pack& pack) {
  PackSummary s;
  s.file_bytes = pack.size();
  for (const ChunkEntry& e : pack.chunks()) {
    s.stored_bytes += e.stored_size;
    s.raw_bytes += e.raw_size;
    switch (ChunkKind(e.kind)) {
      case ChunkKind::Vertices: s.vertices += e.count; break;
      case ChunkKind::Indices: s.triangles += e.count / 3; break;
      case ChunkKind::TextureData: s.texture_bytes += e.raw_size; break;
      default:
        if (!chunk_kind_name(e.kind)) ++s.unknown_chunks;
        break;
    }
  }
  s.batches = pack.table<Batch>().size();
  s.meshes = pack.table<Mesh>().size();
  s.materials = pack.table<Material>().size();
  s.instances = pack.table<Instance>().size();
  s.textures = pack.table<Texture>().size();
  s.lights = pack.table<Light>().size();
  s.tour_points = pack.table<TourSample>().size();
  s.paths = pack.table<AnimationPath>().size();
  return s;
}

std::vector<ChunkDiff> diff(const Pack& a, const Pack& b) {
  using Key = std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>;  // kind, p0, p1, ordinal
  auto keyed = [](const Pack& p) {
    std::map<Key, uint32_t> out;
    std::map<std::tuple<uint32_t, uint32_t, uint32_t>, uint32_t> seen;
    for (uint32_t i = 0; i < p.chunks().size(); ++i) {
      const ChunkEntry& e = p.chunks()[i];
      uint32_t ordinal = seen[{e.kind, e.param0, e.param1}]++;
      out.emplace(Key{e.kind, e.param0, e.param1, ordinal}, i);
    }
    return out;
  };
  const auto ka = keyed(a), kb = keyed(b);
  std::vector<ChunkDiff> out;
  auto make = [](const Key& k) {
    ChunkDiff d{};
    std::tie(d.kind, d.param0, d.param1, d.ordinal) = k;
    return d;
  };
  for (const auto& [k, ia] : ka) {
    ChunkDiff d = make(k);
    const ChunkEntry& ea = a.chunks()[ia];
    d.a_chunk = ia;
    d.a_stored = ea.stored_size;
    d.a_count = ea.count;
    if (auto it = kb.find(k); it != kb.end()) {
      const ChunkEntry& eb = b.chunks()[it->second];
      d.b_chunk = it->second;
      d.b_stored = eb.stored_size;
      d.b_count = eb.count;
      const bool same = ea.checksum == eb.checksum && ea.stored_size == eb.stored_size &&
                        ea.codec == eb.codec && ea.count == eb.count && ea.stride == eb.stride &&
                        ea.flags == eb.flags;
      d.change = same ? ChunkDiff::Change::Same : ChunkDiff::Change::Changed;
    } else {
      d.change = ChunkDiff::Change::Removed;
    }
    out.push_back(d);
  }
  for (const auto& [k, ib] : kb) {
    if (ka.count(k)) continue;
    ChunkDiff d = make(k);
    d.change = ChunkDiff::Change::Added;
    d.b_chunk = ib;
    d.b_stored = b.chunks()[ib].stored_size;
    d.b_count = b.chunks()[ib].count;
    out.push_back(d);
  }
  // Report in the order a reader scans a pack: by position in A, then additions by position in B.
  std::stable_sort(out.begin(), out.end(), [](const ChunkDiff& x, const ChunkDiff& y) {
    auto rank = [](const ChunkDiff& d) {
      return d.a_chunk ? std::pair<int, uint32_t>{0, *d.a_chunk}
                       : std::pair<int, uint32_t>{1, *d.b_chunk};
    };
    return rank(x) < rank(y);
  });
  return out;
}

}  // namespace meadow::pack
