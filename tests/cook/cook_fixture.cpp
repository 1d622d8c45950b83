#include "cook_fixture.h"

#include <stb_image_write.h>

#include <cmath>
#include <cstring>
#include <sstream>

namespace meadow::test {

fs::path test_dir() {
  // Named after the build too (the test program's folder), so two checkouts, or the dev and
  // asan builds, running their tests at once never share a folder.
  static const std::string build = [] {
    std::error_code ec;
    const std::string exe = fs::read_symlink("/proc/self/exe", ec).parent_path().string();
    return std::to_string(std::hash<std::string>{}(exe) % 1000000007u);
  }();
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  // Parameterized names hold '/': one folder each, not a tree.
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  return fs::path(::testing::TempDir()) / ("meadow_" + build) / ("cook_" + name);
}

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::vector<uint8_t> read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  // Two missing files would compare equal: a file that cannot be read is a failure.
  if (!f) ADD_FAILURE() << "cannot read " << p << (fs::exists(p) ? "" : ": no such file");
  return {std::istreambuf_iterator<char>(f), {}};
}

void write_png(const fs::path& p, int w, int h, const std::function<uint32_t(int, int)>& rgba) {
  fs::create_directories(p.parent_path());
  std::vector<uint8_t> px(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint32_t c = rgba(x, y);
      std::memcpy(&px[(size_t(y) * w + x) * 4], &c, 4);
    }
  ASSERT_NE(stbi_write_png(p.c_str(), w, h, 4, px.data(), w * 4), 0);
}

std::string sphere_obj(const std::string& name, const std::string& material, float radius, float cx, float cy,
                       float cz, int segments, int rings, int index_base) {
  std::ostringstream o;
  o << "o " << name << "\nusemtl " << material << "\n";
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      const float th = float(M_PI) * r / rings, ph = 2 * float(M_PI) * s / segments;
      const float x = std::sin(th) * std::cos(ph), y = std::cos(th), z = std::sin(th) * std::sin(ph);
      o << "v " << cx + radius * x << " " << cy + radius * y << " " << cz + radius * z << "\n";
      o << "vn " << x << " " << y << " " << z << "\n";
      o << "vt " << float(s) / segments << " " << float(r) / rings << "\n";
    }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      int a = index_base + r * (segments + 1) + s, b = a + 1, c = a + segments + 1, d = c + 1;
      o << "f " << a << "/" << a << "/" << a << " " << c << "/" << c << "/" << c << " " << b << "/" << b << "/" << b << "\n";
      o << "f " << b << "/" << b << "/" << b << " " << c << "/" << c << "/" << c << " " << d << "/" << d << "/" << d << "\n";
    }
  return o.str();
}

fs::path write_small_scene(const fs::path& dir, int tree_count, bool shelter) {
  fs::remove_all(dir);
  fs::create_directories(dir / "textures");
  write_png(dir / "textures/grass.png", 64, 64, [](int x, int y) { return 0xFF000000u | uint32_t(40 + (x ^ y) % 32) << 8 | 30u; });
  // A leaf: an opaque disc on a transparent card, so coverage changes smoothly with alpha.
  write_png(dir / "textures/leaves.png", 32, 32, [](int x, int y) {
    const float dx = float(x) - 15.5f, dy = float(y) - 15.5f;
    const bool leaf = dx * dx + dy * dy < 144.0f;
    return (leaf ? 0xFF000000u : 0x00000000u) | 0x00208020u;
  });
  write_png(dir / "textures/bark.png", 16, 16, [](int x, int) { return 0xFF203040u + uint32_t(x); });

  // Terrain: an 80 m grid at 4 m spacing (three tiles of 32 m each way), two materials.
  std::ostringstream t;
  t << "mtllib static.mtl\no Terrain\n";
  const int n = 21;
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x)
      t << "v " << (x * 4 - 40) << " " << std::sin(x * 0.5) * std::cos(z * 0.4) << " " << (z * 4 - 40) << "\n";
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) t << "vt " << x * 0.5 << " " << z * 0.5 << "\n";
  t << "usemtl Grass\n";
  for (int z = 0; z + 1 < n; ++z) {
    if (z == n / 2) t << "usemtl Dirt\n";
    for (int x = 0; x + 1 < n; ++x) {
      int a = z * n + x + 1, b = a + 1, c = a + n, d = c + 1;
      t << "f " << a << "/" << a << " " << c << "/" << c << " " << b << "/" << b << "\n";
      t << "f " << b << "/" << b << " " << c << "/" << c << " " << d << "/" << d << "\n";
    }
  }
  // A house: a box, with negative (relative) indices.
  t << "o House\nusemtl Plaster\n";
  for (int i = 0; i < 8; ++i)
    t << "v " << (i & 1 ? 14 : 8) << " " << (i & 2 ? 4 : 0) << " " << (i & 4 ? 6 : 0) << "\n";
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (auto& f : faces) t << "f " << f[0] - 8 << " " << f[1] - 8 << " " << f[2] - 8 << " " << f[3] - 8 << "\n";
  if (shelter) {
    t << "o Shelter\nusemtl Plaster\n";
    for (int i = 0; i < 8; ++i)
      t << "v " << (i & 1 ? -18 : -22) << " " << (i & 2 ? 3.3 : 3) << " " << (i & 4 ? -16 : -20) << "\n";
    for (auto& f : faces) t << "f " << f[0] - 8 << " " << f[1] - 8 << " " << f[2] - 8 << " " << f[3] - 8 << "\n";
  }
  write_text(dir / "static.obj", t.str());
  write_text(dir / "static.mtl",
             "newmtl Grass\nKd 0.3 0.6 0.2\nmap_Kd textures\\grass.png\n"
             "newmtl Dirt\nKd 0.5 0.4 0.3\n"
             "newmtl Plaster\nKd 0.9 0.88 0.8\nNs 12\n");

  // Trees: pine (a cone-ish sphere) and broadleaf (sphere), each trunk + leaves.
  std::string trees = "mtllib trees.mtl\n";
  trees += sphere_obj("pine_trunk", "Bark", 0.3f, 0, 1, 0, 8, 4, 1);
  int base = 1 + 9 * 5;
  trees += sphere_obj("pine_leaves", "Leaves", 1.5f, 0, 3.5f, 0, 24, 12, base);
  base += 25 * 13;
  trees += sphere_obj("oak_trunk", "Bark", 0.4f, 0, 1, 0, 8, 4, base);
  base += 9 * 5;
  trees += sphere_obj("oak_leaves", "Leaves", 2.5f, 0, 4, 0, 32, 16, base);
  write_text(dir / "trees.obj", trees);
  write_text(dir / "trees.mtl",
             "newmtl Bark\nKd 0.4 0.3 0.2\nmap_Kd textures/bark.png\n"
             "newmtl Leaves\nKd 1 1 1\nmap_Kd -s 1 1 1 textures/leaves.png\n");

  write_text(dir / "balloon.obj", "mtllib balloon.mtl\n" + sphere_obj("Envelope", "Fabric", 3, 0, 5, 0, 16, 8, 1));
  write_text(dir / "balloon.mtl", "newmtl Fabric\nKd 0.8 0.2 0.2\n");

  std::ostringstream s;
  s << R"({
  "format": "meadow-scene", "version": 1, "name": "small",
  "groups": {
    "static": {"sources": ["static.obj"]},
    "trees": {
      "prototypes": [
        {"name": "pine", "source": "trees.obj", "objects": ["pine_trunk", "pine_leaves"]},
        {"name": "oak", "source": "trees.obj", "objects": ["oak_trunk", "oak_leaves"]}
      ],
      "instances": [)";
  // The first twelve in a line across the valley; more scattered over the terrain.
  for (int i = 0; i < tree_count; ++i) {
    const int x = i < 12 ? -30 + 5 * i : -36 + (i * 7) % 72, z = i < 12 ? 20 - 3 * i : -36 + (i * 11) % 72;
    s << (i ? ",\n" : "\n") << R"(        {"prototype": ")" << (i % 3 ? "pine" : "oak") << R"(", "position": [)" << x
      << ", 0, " << z << R"(], "rotation": [0, 0.3826834, 0, 0.9238795], "scale": )" << 0.8 + 0.05 * (i % 12) << "}";
  }
  s << R"(
      ]
    },
    "balloon": {"sources": ["balloon.obj"],
      "path": {"sample_rate": 2, "loop": true, "samples": [
        {"position": [0, 20, 0]}, {"position": [10, 22, 0]}, {"position": [10, 24, 10]}, {"position": [0, 22, 10]}]}}
  },
  "lights": [
    {"name": "Sun", "type": "sun", "color": [1, 0.95, 0.85], "intensity": 3, "direction": [-0.4, -0.8, -0.45]},
    {"name": "Campfire", "type": "point", "color": [1, 0.5, 0.15], "intensity": 6, "position": [-12, 0.5, -4], "range": 10},
    {"name": "BarnLamp", "type": "point", "color": [1, 0.85, 0.5], "intensity": 4, "position": [-8, 3, 6], "range": 8},
    {"name": "StreetLampL", "type": "point", "color": [0.6, 0.7, 1], "intensity": 5, "position": [6, 4, 8], "range": 12,
     "night_only": true},
    {"name": "StreetLampR", "type": "point", "color": [0.5, 1, 0.6], "intensity": 5, "position": [12, 4, 8], "range": 12,
     "night_only": true}
  ],
  "tour": {"speed": 4, "waypoints": [
    {"position": [27, 8, -3.5], "target": [0, 2, 0]}, {"position": [20, 7, 5], "target": [-2, 2, 0]},
    {"position": [15, 6, 10], "target": [-3, 2, -2]}, {"position": [5, 5.5, 8], "target": [-8, 2, -2]},
    {"position": [-5, 5.5, 5], "target": [-10, 2, -3]}, {"position": [-10, 6, 0], "target": [-5, 2, 0]},
    {"position": [-5, 6.5, -10], "target": [0, 2, 0]}, {"position": [5, 7, -8], "target": [0, 1, 2]},
    {"position": [15, 7.5, -5], "target": [0, 2, 0]}, {"position": [27, 8, -3.5], "target": [0, 2, 0]}]},
  "fog": {"enabled": false, "density": 0.02},
  "rain": {"drops": 3000},
  "camera": {"position": [27, 8, -3.5], "target": [0, 2, 0]}
})";
  write_text(dir / "scene.json", s.str());
  return dir / "scene.json";
}

meadow::cook::CookResult cook_dir(const fs::path& input, const fs::path& out, unsigned jobs, bool force) {
  meadow::cook::CookSettings st;
  st.input = input;
  st.out_dir = out;
  st.jobs = jobs;
  st.force = force;
  return meadow::cook::cook(st);
}

std::string diags_text(const meadow::cook::CookResult& r) {
  std::string s;
  for (const auto& d : r.diags.items()) s += d.format() + "\n";
  return s;
}

pack::Pack open_pack(const fs::path& p) {
  auto r = pack::Pack::open(p);
  if (!r) throw std::runtime_error(p.string() + ": " + r.error().describe());
  return std::move(r).value();
}

std::vector<glm::vec3> batch_positions(const pack::Pack& p, const pack::Batch& b) {
  using namespace meadow::pack;
  const ChunkEntry& ie = p.chunks()[b.index_chunk];
  const ChunkEntry& ve = p.chunks()[ie.param0];
  const VertexLayout& layout = p.table<VertexLayout>()[ve.param0];
  std::vector<uint8_t> verts(ve.raw_size), idx(ie.raw_size);
  if (!p.decode(ie.param0, verts) || !p.decode(b.index_chunk, idx)) return {};
  std::vector<glm::vec3> out;
  for (uint32_t k = b.first_index; k < b.first_index + b.index_count; ++k) {
    uint32_t i = 0;
    if (ie.stride == 2) {
      uint16_t v;
      std::memcpy(&v, &idx[k * 2], 2);
      i = v;
    } else {
      std::memcpy(&i, &idx[k * 4], 4);
    }
    const uint8_t* v = &verts[size_t(i + b.base_vertex) * layout.stride];
    glm::vec3 pos;
    if (layout.attributes[0].format == uint8_t(AttributeFormat::Float32x3)) {
      std::memcpy(&pos, v, 12);
    } else {
      uint16_t q[3];
      std::memcpy(q, v, 6);
      for (int c = 0; c < 3; ++c) pos[c] = b.quant_offset[c] + b.quant_scale[c] * float(q[c]) / 65535.0f;
    }
    out.push_back(pos);
  }
  return out;
}

}  // namespace meadow::test
