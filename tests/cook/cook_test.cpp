#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <fstream>
#include <iterator>
#include <numeric>
#include <random>
#include <sstream>
#include <tuple>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "cook_fixture.h"
#include "meadow/cook/geometry.h"
#include "meadow/cook/texture.h"
#include "meadow/cook/texture_cache.h"
#include "meadow/pack/texels.h"

#include <squish.h>

#include <cmath>
#include <cstring>
#include "../../pipeline/cook/src/cache.h"  // the cache's stamps, tested directly

using namespace meadow;
using namespace meadow::test;
using cook::CookResult;

namespace {

class SmallScene : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_dir();
    fs::remove_all(dir_);
    scene_ = write_small_scene(dir_ / "src");
    out_ = dir_ / "out";
  }
  fs::path dir_, scene_, out_;
};

uint64_t lod0_triangles(const pack::Pack& p) {
  uint64_t t = 0;
  for (const pack::Batch& b : p.table<pack::Batch>())
    if (b.lod == 0) t += b.index_count / 3;
  return t;
}

// The report of one pack; a report without it throws, which fails the test.
const cook::PackReport& pack_report(const CookResult& r, const std::string& file) {
  auto it = std::find_if(r.packs.begin(), r.packs.end(), [&](const cook::PackReport& p) { return p.file == file; });
  if (it == r.packs.end()) throw std::runtime_error("the report has no " + file);
  return *it;
}

}  // namespace

TEST_F(SmallScene, CooksEveryPackAndTheyValidate) {
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  for (const char* f : {"static.mpk", "trees.mpk", "balloon.mpk", "scene.mpk"}) {
    auto p = pack::Pack::open(out_ / f);
    EXPECT_TRUE(p.ok()) << f << ": " << (p.ok() ? "" : p.error().describe());
  }
}

TEST_F(SmallScene, StaticAndDynamicGeometryAreSplitByGroup) {
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  pack::Pack st = open_pack(out_ / "static.mpk");
  pack::Pack trees = open_pack(out_ / "trees.mpk");
  pack::Pack balloon = open_pack(out_ / "balloon.mpk");
  EXPECT_EQ(st.kind(), pack::PackKind::Static);
  // Terrain 20x20 cells x 2 + the house's 6 quads.
  EXPECT_EQ(lod0_triangles(st), 800u + 12u);
  // 80 m of terrain in 32 m tiles: at least 3 x 3 tile meshes, each with bounds.
  EXPECT_GE(st.table<pack::Mesh>().size(), 9u);
  std::set<std::string> materials;
  for (const auto& m : st.table<pack::Material>()) materials.insert(std::string(st.string(m.name)));
  EXPECT_EQ(materials, (std::set<std::string>{"Grass", "Dirt", "Plaster"}));
  EXPECT_TRUE(st.table<pack::Instance>().empty());

  EXPECT_EQ(trees.kind(), pack::PackKind::Trees);
  ASSERT_EQ(trees.table<pack::Mesh>().size(), 2u);
  EXPECT_EQ(trees.string(trees.table<pack::Mesh>()[0].name), "pine");
  EXPECT_EQ(trees.table<pack::Instance>().size(), 12u);
  EXPECT_EQ(balloon.kind(), pack::PackKind::Balloon);
  ASSERT_EQ(balloon.table<pack::AnimationPath>().size(), 1u);
  EXPECT_EQ(balloon.table<pack::PathSample>().size(), 4u);
  EXPECT_TRUE(balloon.table<pack::AnimationPath>()[0].flags & pack::kPathLoops);
}

TEST_F(SmallScene, TreeInstancesCarryTransformsBoundsAndWindPhases) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  pack::Pack trees = open_pack(out_ / "trees.mpk");
  auto inst = trees.table<pack::Instance>();
  ASSERT_EQ(inst.size(), 12u);
  std::set<float> phases;
  for (size_t i = 0; i < inst.size(); ++i) {
    EXPECT_EQ(inst[i].mesh, i % 3 ? 0u : 1u);
    EXPECT_FLOAT_EQ(inst[i].transform[3], -30.0f + 5.0f * float(i));  // x translation
    EXPECT_FLOAT_EQ(inst[i].transform[11], 20.0f - 3.0f * float(i));
    EXPECT_LE(inst[i].bounds.min[0], inst[i].transform[3]);
    EXPECT_GE(inst[i].bounds.max[0], inst[i].transform[3]);
    EXPECT_GT(inst[i].bounds.max[1], 3.0f);  // the crown is up there
    phases.insert(inst[i].params[0]);
  }
  EXPECT_GT(phases.size(), 8u) << "trees should not all sway in step";
}

TEST_F(SmallScene, DecodedPositionsMatchTheSourceWithinQuantization) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  pack::Pack st = open_pack(out_ / "static.mpk");
  int house_batches = 0;
  for (const pack::Batch& b : st.table<pack::Batch>()) {
    auto pos = batch_positions(st, b);
    ASSERT_EQ(pos.size(), b.index_count);
    for (const glm::vec3& p : pos)
      for (int c = 0; c < 3; ++c) {
        ASSERT_GE(p[c], b.bounds.min[c] - 0.002f);
        ASSERT_LE(p[c], b.bounds.max[c] + 0.002f);
      }
    if (st.string(st.table<pack::Material>()[b.material].name) != "Plaster") continue;
    ++house_batches;
    // Every decoded corner of the house lies on its box within a millimetre.
    for (const glm::vec3& p : pos) {
      for (float v : {p.x}) EXPECT_TRUE(std::abs(v - 8) < 1e-3f || std::abs(v - 14) < 1e-3f) << v;
      EXPECT_TRUE(std::abs(p.y) < 1e-3f || std::abs(p.y - 4) < 1e-3f) << p.y;
      EXPECT_TRUE(std::abs(p.z) < 1e-3f || std::abs(p.z - 6) < 1e-3f) << p.z;
    }
  }
  EXPECT_GE(house_batches, 1);
}

TEST_F(SmallScene, TexturesAreMipmappedAndCutoutIsInferredFromAlpha) {
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  pack::Pack trees = open_pack(out_ / "trees.mpk");
  bool found_leaves = false;
  for (const pack::Material& m : trees.table<pack::Material>()) {
    if (trees.string(m.name) != "Leaves") continue;
    found_leaves = true;
    EXPECT_EQ(m.alpha_mode, uint8_t(pack::AlphaMode::Cutout));
    EXPECT_TRUE(m.flags & pack::kMaterialCutoutInferred);
    ASSERT_NE(m.base_color_texture, pack::kNone);
    const pack::Texture& t = trees.table<pack::Texture>()[m.base_color_texture];
    EXPECT_EQ(t.width, 32u);
    EXPECT_EQ(t.mip_count, 6);  // 32, 16, 8, 4, 2, 1
    EXPECT_TRUE(t.flags & pack::kTextureSrgb);
    EXPECT_TRUE(t.flags & pack::kTextureCutoutCoverage);
    // Block-compressed with alpha, and coverage is kept: the disc covers 44% of the card at
    // level 0, and about as much at level 2 once its blocks are decoded.
    EXPECT_EQ(t.format, uint8_t(pack::TextureFormat::BC3));
    std::vector<uint8_t> mip2;
    ASSERT_TRUE(pack::decode_texels(pack::TextureFormat(t.format), 8, 8,
                                    trees.stored(*trees.texture_mip(m.base_color_texture, 0, 2)), mip2));
    int pass = 0;
    for (size_t i = 3; i < mip2.size(); i += 4) pass += mip2[i] >= 128;
    EXPECT_NEAR(double(pass) / double(mip2.size() / 4), 0.44, 0.08);
  }
  EXPECT_TRUE(found_leaves);
  bool noted = false;
  for (const auto& p : r.packs)
    for (const auto& n : p.notes) noted |= n.find("cutout inferred") != std::string::npos;
  EXPECT_TRUE(noted) << "the report says when cutout was inferred";
}

TEST(MeshProcessing, VerticesNoTriangleUsesAreDroppedEvenWhenNormalsAreComputed) {
  // An indexed mesh as a file may hold it: a quad, and two stray vertices no face uses.
  cook::Triangles in;
  for (glm::vec3 p : {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(1, 0, 1), glm::vec3(0, 0, 1),
                      glm::vec3(5, 5, 5), glm::vec3(-5, 5, 5)})
    in.vertices.push_back({p, glm::vec3(0), glm::vec2(0)});
  in.indices = {0, 2, 1, 0, 3, 2};
  in.has_normals = false;
  cook::ProcessedMesh out = cook::process_mesh(in);
  ASSERT_EQ(out.indices.size(), 6u);
  EXPECT_EQ(out.vertices.size(), 4u);
  for (const cook::Vertex& v : out.vertices) EXPECT_NEAR(std::abs(v.normal.y), 1.0f, 1e-5f);
}

namespace {

// A bumpy grid of `n` x `n` quads, its corners unwelded (one vertex a corner, as an OBJ gives
// them), with normals and UVs.
cook::Triangles bumpy_grid(int n) {
  cook::Triangles in;
  auto corner = [&](int x, int z) {
    const float h = 0.3f * std::sin(float(x) * 0.7f) * std::cos(float(z) * 0.4f);
    in.vertices.push_back({glm::vec3(float(x), h, float(z)), glm::normalize(glm::vec3(-h, 1.0f, h)),
                           glm::vec2(float(x) / float(n), float(z) / float(n))});
  };
  for (int z = 0; z < n; ++z)
    for (int x = 0; x < n; ++x) {
      const uint32_t base = uint32_t(in.vertices.size());
      corner(x, z), corner(x + 1, z), corner(x + 1, z + 1), corner(x, z + 1);
      for (uint32_t k : {0u, 2u, 1u, 0u, 3u, 2u}) in.indices.push_back(base + k);
    }
  return in;
}

}  // namespace

TEST(MeshProcessing, GeometryWrittenWithTwoJobsHasTheSameBytesAsWithOne) {
  // Groups of two meshes, the largest split into pieces of at most 2,000 vertices.
  std::vector<cook::BatchGroup> groups;
  for (int n : {64, 8, 100, 3}) {
    for (cook::ProcessedMesh& piece : cook::split_mesh(cook::process_mesh(bumpy_grid(n)), 2000)) {
      cook::BatchGroup g;
      g.mesh = n == 64 || n == 3 ? 0u : 1u;
      g.material = uint32_t(groups.size() % 2);
      g.vertices = std::move(piece.vertices);
      g.lods.push_back({std::move(piece.indices), 0.0f, false});
      groups.push_back(std::move(g));
    }
  }
  ASSERT_GT(groups.size(), 8u) << "the large grids are split";
  const std::vector<std::string> names = {"a", "b"};
  for (bool compress : {true, false}) {
    pack::PackBuilder one(pack::PackKind::Model), two(pack::PackKind::Model);
    const cook::GeometryStats s1 = cook::write_geometry(one, groups, names, compress, 1);
    const cook::GeometryStats s2 = cook::write_geometry(two, groups, names, compress, 2);
    EXPECT_EQ(one.serialize(), two.serialize());
    EXPECT_EQ(s1.acmr, s2.acmr);
    EXPECT_EQ(s1.atvr, s2.atvr);
    EXPECT_EQ(s1.vertices, s2.vertices);
  }
}

TEST(MeshProcessing, CandidateOrdersMadeOnTwoThreadsGiveTheSameMesh) {
  // Both ways the choice goes: a large grid keeps the FIFO order, a small one meshopt's general
  // order (which a 16-entry FIFO order beats only on larger grid-like meshes).
  for (const auto& [mesh, fifo] : {std::pair{bumpy_grid(80), true}, std::pair{bumpy_grid(24), false}}) {
    cook::ProcessOptions serial, parallel;
    parallel.parallel_orders = true;
    const cook::ProcessedMesh a = cook::process_mesh(mesh, serial), b = cook::process_mesh(mesh, parallel);
    EXPECT_EQ(a.fifo_order, fifo) << "the candidate kept (each kind of mesh takes its own path)";
    EXPECT_EQ(b.fifo_order, fifo);
    EXPECT_EQ(a.indices, b.indices);
    ASSERT_EQ(a.vertices.size(), b.vertices.size());
    EXPECT_EQ(std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * sizeof(cook::Vertex)), 0);
    EXPECT_EQ(a.stats.acmr_after, b.stats.acmr_after);
    EXPECT_LT(a.stats.acmr_after, a.stats.acmr_before);
  }
}

TEST(TextureCook, UnseenTexelsTakeTheColourOfTheSeenOnesSoEdgesDoNotDarken) {
  // A green disc on a card whose cut-away part is black, as paint programs export it.
  const uint32_t n = 32;
  std::vector<uint8_t> rgba(n * n * 4, 0);
  auto inside = [](uint32_t x, uint32_t y) {
    const float dx = float(x) - 15.5f, dy = float(y) - 15.5f;
    return dx * dx + dy * dy < 100.0f;
  };
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x)
      if (inside(x, y)) {
        uint8_t* p = &rgba[(y * n + x) * 4];
        p[0] = 40, p[1] = 160, p[2] = 30, p[3] = 255;
      }
  cook::TextureOptions opt;
  opt.cutout = true;
  cook::CookedTexture t = cook::cook_texture("leaf", rgba, n, n, cook::TextureUsage::Color, opt);
  ASSERT_EQ(t.mips.size(), 6u);
  const auto& top = t.mips[0];
  for (uint32_t i = 0; i < n * n; ++i) {
    EXPECT_EQ(top[i * 4 + 3], rgba[i * 4 + 3]) << "alpha is kept";
    if (rgba[i * 4 + 3] == 255) {
      EXPECT_EQ(top[i * 4 + 1], 160) << "seen texels are kept";
    } else {
      // The cut-away texels carry the disc's colour now, corners included.
      EXPECT_NEAR(top[i * 4 + 0], 40, 2);
      EXPECT_NEAR(top[i * 4 + 1], 160, 2);
      EXPECT_NEAR(top[i * 4 + 2], 30, 2);
    }
  }
  // So every mip stays green all over: no black mixed in at the edge of the disc.
  for (size_t m = 1; m < t.mips.size(); ++m)
    for (size_t i = 0; i < t.mips[m].size(); i += 4) EXPECT_GT(t.mips[m][i + 1], 150) << "mip " << m;
  // An opaque texture is left alone.
  std::vector<uint8_t> opaque(n * n * 4, 255);
  cook::CookedTexture o = cook::cook_texture("white", opaque, n, n, cook::TextureUsage::Color, {});
  EXPECT_EQ(o.mips[0], opaque);
}

TEST_F(SmallScene, ScenePackHoldsLightsTourSettingsAndPackHashes) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  pack::Pack sc = open_pack(out_ / "scene.mpk");
  auto lights = sc.table<pack::Light>();
  ASSERT_EQ(lights.size(), 5u);
  EXPECT_EQ(lights[0].type, uint8_t(pack::LightType::Directional));
  for (int i = 1; i < 5; ++i) EXPECT_EQ(lights[i].type, uint8_t(pack::LightType::Point));
  // The street lamps are night only (scene.json's night_only); the sun, campfire and barn lamp not.
  for (const pack::Light& l : lights)
    EXPECT_EQ(l.flags, std::string(sc.string(l.name)).starts_with("StreetLamp") ? pack::kLightNightOnly : 0)
        << sc.string(l.name);
  auto tour = sc.table<pack::TourSample>();
  ASSERT_GT(tour.size(), 50u);
  // The baked path passes through the waypoints: it starts and ends at the first one.
  EXPECT_NEAR(tour.front().position[0], 27.0f, 1e-3f);
  EXPECT_NEAR(tour.back().position[0], 27.0f, 1e-3f);
  // Equal arc-length spacing (constant speed).
  for (size_t i = 1; i + 1 < tour.size(); ++i) EXPECT_NEAR(tour[i].arc_length - tour[i - 1].arc_length, 0.5f, 1e-3f);
  EXPECT_NEAR(tour.back().time, tour.back().arc_length / 4.0f, 1e-3f);
  const pack::SceneSettings* set = sc.single<pack::SceneSettings>();
  ASSERT_NE(set, nullptr);
  EXPECT_EQ(set->rain_drop_count, 3000u);
  EXPECT_FLOAT_EQ(set->fog_density, 0.02f);
  ASSERT_EQ(sc.table<pack::PackRef>().size(), 3u);
  for (const pack::PackRef& ref : sc.table<pack::PackRef>()) {
    pack::Pack other = open_pack(out_ / std::string(sc.string(ref.file)));
    EXPECT_EQ(ref.content_hash, other.header().content_hash) << sc.string(ref.file);
    EXPECT_EQ(ref.kind, uint16_t(other.kind()));
  }
}

TEST_F(SmallScene, OptimizationImprovesTheVertexCacheAndLodsSimplifyWithinTheirBound) {
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  std::set<std::string> with_geometry;
  for (const auto& p : r.packs) {
    if (!p.geometry.triangles) continue;
    with_geometry.insert(p.file);
    EXPECT_LE(p.mesh.acmr_after, p.mesh.acmr_before + 1e-9) << p.file;
    EXPECT_LE(p.geometry.acmr, p.mesh.acmr_before + 1e-9) << p.file << " (as stored)";
    EXPECT_LE(p.mesh.overdraw_after, p.mesh.overdraw_before * 1.05 + 1e-9) << p.file;
  }
  EXPECT_EQ(with_geometry, (std::set<std::string>{"static.mpk", "trees.mpk", "balloon.mpk"}));
  const cook::PackReport& trees = pack_report(r, "trees.mpk");
  ASSERT_EQ(trees.lods.size(), 2u) << "a pine and an oak";
  for (const auto& [name, lods] : trees.lods) {
    ASSERT_EQ(lods.size(), 3u) << name;
    EXPECT_EQ(lods[0].error, 0.0f);
    EXPECT_LT(lods[1].triangles, lods[0].triangles) << name;
    EXPECT_LT(lods[2].triangles, lods[1].triangles) << name;
    EXPECT_LE(lods[1].error, 0.02f) << name;
    EXPECT_LE(lods[2].error, 0.08f) << name;
  }
  // LOD 0 keeps every source triangle: pine = trunk 8x4x2 + leaves 24x12x2.
  EXPECT_EQ(trees.lods.at("pine")[0].triangles, 64u + 576u);
}

TEST_F(SmallScene, AFarFormBecomesThePrototypesCoarsestLodAndNothingElse) {
  // The pine gets a crossed pair of cards (4 triangles) as its far form; the oak has none.
  {
    std::ofstream obj(scene_.parent_path() / "trees.obj", std::ios::app);
    obj << "o pine_far\nusemtl Leaves\n"
           "v -2 0 0\nv 2 0 0\nv 2 6 0\nv -2 6 0\nv 0 0 2\nv 0 0 -2\nv 0 6 -2\nv 0 6 2\n"
           "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 1 0\nvt 1 1\n"
           "f -8/-6 -7/-5 -6/-4 -5/-3\nf -4/-5 -3/-2 -2/-1 -1/-4\n";
  }
  const std::vector<uint8_t> bytes = read_bytes(scene_);
  std::string json(bytes.begin(), bytes.end());
  const std::string pine = R"("objects": ["pine_trunk", "pine_leaves"])";
  ASSERT_NE(json.find(pine), std::string::npos);
  json.replace(json.find(pine), pine.size(), pine + R"(, "far": ["pine_far"])");
  write_text(scene_, json);

  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  const auto& lods = pack_report(r, "trees.mpk").lods;
  ASSERT_EQ(lods.at("pine").size(), 3u);
  EXPECT_EQ(lods.at("pine")[0].triangles, 64u + 576u) << "LOD 0 is the tree alone";
  EXPECT_FALSE(lods.at("pine")[1].far_form);
  EXPECT_TRUE(lods.at("pine")[2].far_form);
  EXPECT_EQ(lods.at("pine")[2].triangles, 4u) << "LOD 2 is the far form alone";
  EXPECT_FALSE(lods.at("oak")[2].far_form) << "without one, LOD 2 simplifies the tree";
  EXPECT_LT(lods.at("oak")[2].triangles, lods.at("oak")[1].triangles);

  // In the pack: the pine's mesh has three LODs, and its LOD 2 batches draw those 4 triangles.
  pack::Pack trees = open_pack(out_ / "trees.mpk");
  const auto meshes = trees.table<pack::Mesh>();
  const auto batches = trees.table<pack::Batch>();
  bool found = false;
  for (const pack::Mesh& m : meshes) {
    if (trees.string(m.name) != "pine") continue;
    found = true;
    EXPECT_EQ(m.lod_count, 3u);
    uint32_t far_indices = 0;
    for (uint32_t b = m.first_batch; b < m.first_batch + m.batch_count; ++b) {
      EXPECT_GT(batches[b].index_count, 0u) << "no empty batches";
      if (batches[b].lod == 2) far_indices += batches[b].index_count;
    }
    EXPECT_EQ(far_indices, 12u);
  }
  EXPECT_TRUE(found);
}

TEST_F(SmallScene, CookingIsDeterministicAcrossRunsAndJobCounts) {
  ASSERT_EQ(cook_dir(scene_, dir_ / "a", 1).status, CookResult::Status::Ok);
  ASSERT_EQ(cook_dir(scene_, dir_ / "b", 2).status, CookResult::Status::Ok);
  ASSERT_EQ(cook_dir(scene_, dir_ / "c", 1).status, CookResult::Status::Ok);
  for (const char* f : {"static.mpk", "trees.mpk", "balloon.mpk", "scene.mpk"}) {
    EXPECT_EQ(read_bytes(dir_ / "a" / f), read_bytes(dir_ / "b" / f)) << f << " differs between --jobs 1 and 2";
    EXPECT_EQ(read_bytes(dir_ / "a" / f), read_bytes(dir_ / "c" / f)) << f << " differs between runs";
  }
}

TEST_F(SmallScene, AnUnchangedSceneIsNotCookedAgainAndAChangeRecooksWhatItTouches) {
  CookResult first = cook_dir(scene_, out_);
  ASSERT_EQ(first.status, CookResult::Status::Ok);
  ASSERT_EQ(first.packs.size(), 4u);
  for (const auto& p : first.packs) EXPECT_TRUE(p.cooked) << p.file;

  CookResult again = cook_dir(scene_, out_);
  ASSERT_EQ(again.status, CookResult::Status::Ok);
  ASSERT_EQ(again.packs.size(), 4u);
  for (const auto& p : again.packs) EXPECT_FALSE(p.cooked) << p.file << " was cooked again";

  // A new leaf texture changes the trees, and so the scene pack that names them.
  write_png(dir_ / "src/textures/leaves.png", 32, 32, [](int x, int) { return x < 16 ? 0xFF10A010u : 0x00000000u; });
  const auto static_before = read_bytes(out_ / "static.mpk");
  CookResult third = cook_dir(scene_, out_);
  ASSERT_EQ(third.status, CookResult::Status::Ok) << diags_text(third);
  std::map<std::string, bool> cooked;
  for (const auto& p : third.packs) cooked[p.file] = p.cooked;
  ASSERT_EQ(cooked.size(), 4u);
  EXPECT_FALSE(cooked["static.mpk"]);
  EXPECT_TRUE(cooked["trees.mpk"]);
  EXPECT_FALSE(cooked["balloon.mpk"]);
  EXPECT_TRUE(cooked["scene.mpk"]);
  EXPECT_EQ(read_bytes(out_ / "static.mpk"), static_before);

  CookResult forced = cook_dir(scene_, out_, 1, true);
  ASSERT_EQ(forced.status, CookResult::Status::Ok) << diags_text(forced);
  ASSERT_EQ(forced.packs.size(), 4u);
  for (const auto& p : forced.packs) EXPECT_TRUE(p.cooked) << p.file;
}

namespace {
nlohmann::json read_json(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}
void write_json(const fs::path& p, const nlohmann::json& j) { std::ofstream(p) << j.dump(2); }
std::map<std::string, bool> cooked_of(const CookResult& r) {
  std::map<std::string, bool> cooked;
  for (const auto& p : r.packs) cooked[p.file] = p.cooked;
  return cooked;
}
struct Identity {
  ino_t inode;
  int64_t mtime_ns;
  bool operator==(const Identity&) const = default;
};
Identity identity(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return {st.st_ino, int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec};
}
}  // namespace

TEST_F(SmallScene, EachPackIsKeyedOnThePartOfTheSceneItReads) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  const Identity static_before = identity(out_ / "static.mpk");

  // A moved tree: the trees, and the scene pack that names them by hash.
  nlohmann::json j = read_json(scene_);
  j["groups"]["trees"]["instances"][0]["position"][0] = j["groups"]["trees"]["instances"][0]["position"][0].get<double>() + 1.5;
  write_json(scene_, j);
  CookResult moved = cook_dir(scene_, out_);
  ASSERT_EQ(moved.status, CookResult::Status::Ok) << diags_text(moved);
  auto cooked = cooked_of(moved);
  ASSERT_EQ(cooked.size(), 4u);
  EXPECT_FALSE(cooked["static.mpk"]);
  EXPECT_TRUE(cooked["trees.mpk"]);
  EXPECT_FALSE(cooked["balloon.mpk"]);
  EXPECT_TRUE(cooked["scene.mpk"]);
  EXPECT_EQ(identity(out_ / "static.mpk"), static_before) << "static.mpk was not touched";

  // A changed light: the scene pack alone.
  j["lights"][0]["intensity"] = j["lights"][0]["intensity"].get<double>() * 2 + 1;
  write_json(scene_, j);
  CookResult lit = cook_dir(scene_, out_);
  ASSERT_EQ(lit.status, CookResult::Status::Ok) << diags_text(lit);
  cooked = cooked_of(lit);
  ASSERT_EQ(cooked.size(), 4u);
  EXPECT_FALSE(cooked["static.mpk"]);
  EXPECT_FALSE(cooked["trees.mpk"]);
  EXPECT_FALSE(cooked["balloon.mpk"]);
  EXPECT_TRUE(cooked["scene.mpk"]);

  // And the description as it was, untouched since: nothing to do.
  CookResult again = cook_dir(scene_, out_);
  ASSERT_EQ(again.status, CookResult::Status::Ok);
  ASSERT_EQ(again.packs.size(), 4u);
  for (const auto& p : again.packs) EXPECT_FALSE(p.cooked) << p.file;

  // A tree moved, then a cook of the static pack alone: it must not vouch for the trees, so
  // the next whole cook still cooks them (and the scene that names them).
  j["groups"]["trees"]["instances"][0]["position"][2] = j["groups"]["trees"]["instances"][0]["position"][2].get<double>() + 2.0;
  write_json(scene_, j);
  cook::CookSettings only_static;
  only_static.input = scene_;
  only_static.out_dir = out_;
  only_static.only = "static";
  ASSERT_EQ(cook::cook(only_static).status, CookResult::Status::Ok);
  CookResult whole = cook_dir(scene_, out_);
  ASSERT_EQ(whole.status, CookResult::Status::Ok) << diags_text(whole);
  cooked = cooked_of(whole);
  ASSERT_EQ(cooked.size(), 4u);
  EXPECT_FALSE(cooked["static.mpk"]);
  EXPECT_TRUE(cooked["trees.mpk"]) << "the moved tree reaches trees.mpk";
  EXPECT_TRUE(cooked["scene.mpk"]);
}

TEST_F(SmallScene, APackCookedToTheBytesItHadIsNotRewritten) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  std::map<std::string, Identity> before;
  for (const char* f : {"static.mpk", "trees.mpk", "balloon.mpk", "scene.mpk"}) before[f] = identity(out_ / f);
  CookResult forced = cook_dir(scene_, out_, 1, true);
  ASSERT_EQ(forced.status, CookResult::Status::Ok) << diags_text(forced);
  ASSERT_EQ(forced.packs.size(), 4u);
  for (const auto& p : forced.packs) {
    EXPECT_TRUE(p.cooked) << p.file;
    EXPECT_FALSE(p.rewritten) << p.file << " had these bytes already";
    EXPECT_EQ(identity(out_ / p.file), before[p.file]) << p.file << " keeps its identity: an open viewer does not reload it";
  }
}

TEST_F(SmallScene, EachPackIsABuildStepOfItsOwnAndTheStepsMayRunSideBySide) {
  auto only = [&](const std::string& pack, const fs::path& out) {
    cook::CookSettings st;
    st.input = scene_;
    st.out_dir = out;
    st.only = pack;
    return cook::cook(st);
  };
  // The scene pack's step needs the others' files: before them it says which to cook first.
  CookResult early = only("scene", out_);
  EXPECT_EQ(early.status, CookResult::Status::BadInput);
  EXPECT_NE(diags_text(early).find("static.mpk: error: not cooked yet"), std::string::npos) << diags_text(early);
  EXPECT_NE(diags_text(early).find("--only static"), std::string::npos) << diags_text(early);

  // The three geometry steps at once (as Ninja runs them), then the scene's.
  std::vector<CookResult> results(3);
  std::vector<std::thread> steps;
  const char* packs[] = {"static", "trees", "balloon"};
  for (int i = 0; i < 3; ++i) steps.emplace_back([&, i] { results[size_t(i)] = only(packs[i], out_); });
  for (auto& t : steps) t.join();
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(results[size_t(i)].status, CookResult::Status::Ok) << packs[i] << ": " << diags_text(results[size_t(i)]);
    ASSERT_EQ(results[size_t(i)].packs.size(), 1u) << "one step, one pack";
    EXPECT_EQ(results[size_t(i)].packs[0].file, std::string(packs[i]) + ".mpk");
  }
  CookResult last = only("scene", out_);
  ASSERT_EQ(last.status, CookResult::Status::Ok) << diags_text(last);
  ASSERT_EQ(last.packs.size(), 1u);

  // The same bytes as one cook of everything, and the cache knows every step's pack: a whole
  // cook afterwards has nothing to do.
  ASSERT_EQ(cook_dir(scene_, dir_ / "whole").status, CookResult::Status::Ok);
  for (const char* f : {"static.mpk", "trees.mpk", "balloon.mpk", "scene.mpk"})
    EXPECT_EQ(read_bytes(out_ / f), read_bytes(dir_ / "whole" / f)) << f;
  CookResult after = cook_dir(scene_, out_);
  ASSERT_EQ(after.status, CookResult::Status::Ok);
  ASSERT_EQ(after.packs.size(), 4u);
  for (const auto& p : after.packs) EXPECT_FALSE(p.cooked) << p.file;
}

namespace {
std::vector<fs::path> cache_entries(const fs::path& out, const std::string& pack) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cook::texture_cache_dir(out, pack)))
    if (e.path().extension() == ".tex") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}
void move_first_tree(const fs::path& scene, double dx) {
  nlohmann::json j = read_json(scene);
  j["groups"]["trees"]["instances"][0]["position"][0] = j["groups"]["trees"]["instances"][0]["position"][0].get<double>() + dx;
  write_json(scene, j);
}
// Six small faces of a day sky, named in the scene.
void add_sky(const fs::path& scene) {
  nlohmann::json j = read_json(scene);
  const char* faces[] = {"px", "nx", "py", "ny", "pz", "nz"};
  for (int f = 0; f < 6; ++f) {
    write_png(scene.parent_path() / "sky" / (std::string("day_") + faces[f] + ".png"), 32, 32,
              [f](int x, int y) { return 0xFF000000u | uint32_t(120 + 20 * f) << 16 | uint32_t(150 + x) << 8 | uint32_t(200 + y); });
    j["sky"]["day"][faces[f]] = std::string("sky/day_") + faces[f] + ".png";
  }
  write_json(scene, j);
}
}  // namespace

TEST_F(SmallScene, ARecookReadsUnchangedTexturesBackAndMakesTheSamePack) {
  add_sky(scene_);
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  const size_t tree_textures = cache_entries(out_, "trees.mpk").size();
  ASSERT_GE(tree_textures, 2u) << "bark and leaves are kept";
  ASSERT_EQ(cache_entries(out_, "scene.mpk").size(), 1u) << "the day sky is kept";

  // A moved tree re-cooks trees.mpk and scene.mpk: their textures come from the cache.
  move_first_tree(scene_, 1.5);
  CookResult moved = cook_dir(scene_, out_);
  ASSERT_EQ(moved.status, CookResult::Status::Ok) << diags_text(moved);
  for (const char* file : {"trees.mpk", "scene.mpk"}) {
    const cook::PackReport& p = pack_report(moved, file);
    ASSERT_TRUE(p.cooked) << file;
    ASSERT_FALSE(p.texture_details.empty()) << file;
    for (const cook::TextureReport& t : p.texture_details) EXPECT_TRUE(t.cached) << file << ": " << t.name;
  }
  // ... and make exactly the packs a cook from scratch (--force: every texture encoded) makes.
  const std::vector<uint8_t> trees = read_bytes(out_ / "trees.mpk"), scene = read_bytes(out_ / "scene.mpk");
  CookResult forced = cook_dir(scene_, dir_ / "fresh", 1, true);
  ASSERT_EQ(forced.status, CookResult::Status::Ok) << diags_text(forced);
  ASSERT_FALSE(pack_report(forced, "trees.mpk").texture_details.empty());
  for (const cook::TextureReport& t : pack_report(forced, "trees.mpk").texture_details) EXPECT_FALSE(t.cached) << t.name;
  EXPECT_EQ(read_bytes(dir_ / "fresh" / "trees.mpk"), trees);
  EXPECT_EQ(read_bytes(dir_ / "fresh" / "scene.mpk"), scene);

  // A repainted leaf texture is encoded again, the unchanged bark is not, and the folder
  // keeps only what the last cook used.
  const std::vector<fs::path> before = cache_entries(out_, "trees.mpk");
  write_png(dir_ / "src/textures/leaves.png", 32, 32, [](int x, int y) { return ((x + y) % 4 ? 0xFF20A040u : 0x00000000u); });
  CookResult repainted = cook_dir(scene_, out_);
  ASSERT_EQ(repainted.status, CookResult::Status::Ok) << diags_text(repainted);
  std::map<std::string, bool> cached;
  for (const cook::TextureReport& t : pack_report(repainted, "trees.mpk").texture_details) cached[t.name] = t.cached;
  ASSERT_EQ(cached.count("leaves.png"), 1u);
  ASSERT_EQ(cached.count("bark.png"), 1u);
  EXPECT_FALSE(cached["leaves.png"]);
  EXPECT_TRUE(cached["bark.png"]);
  const std::vector<fs::path> after = cache_entries(out_, "trees.mpk");
  EXPECT_EQ(after.size(), tree_textures) << "the old leaves entry is gone";
  EXPECT_NE(after, before);
}

TEST_F(SmallScene, ADamagedTextureCacheEntryIsEncodedAgainNotTrusted) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  const std::vector<uint8_t> trees = read_bytes(out_ / "trees.mpk");
  const std::vector<fs::path> entries = cache_entries(out_, "trees.mpk");
  ASSERT_FALSE(entries.empty());
  // One entry with a flipped byte in its blocks, one cut short, the rest left alone.
  std::vector<uint8_t> bytes = read_bytes(entries[0]);
  ASSERT_GT(bytes.size(), 200u);
  bytes[bytes.size() - 100] ^= 0x40;
  std::ofstream(entries[0], std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (entries.size() > 1) fs::resize_file(entries[1], fs::file_size(entries[1]) / 2);

  move_first_tree(scene_, 1.5);
  CookResult moved = cook_dir(scene_, out_);
  ASSERT_EQ(moved.status, CookResult::Status::Ok) << diags_text(moved);
  size_t encoded = 0;
  for (const cook::TextureReport& t : pack_report(moved, "trees.mpk").texture_details) encoded += !t.cached;
  EXPECT_EQ(encoded, std::min<size_t>(entries.size(), 2)) << "each damaged entry is a miss";
  move_first_tree(scene_, -1.5);  // back where it was: the same pack as the first cook
  CookResult back = cook_dir(scene_, out_);
  ASSERT_EQ(back.status, CookResult::Status::Ok) << diags_text(back);
  EXPECT_EQ(read_bytes(out_ / "trees.mpk"), trees);
  const cook::PackReport& p = pack_report(back, "trees.mpk");
  ASSERT_FALSE(p.texture_details.empty());
  for (const cook::TextureReport& t : p.texture_details) EXPECT_TRUE(t.cached) << t.name << ": the damaged entries were rewritten whole";
}

TEST_F(SmallScene, TexturesFromTheCacheMakeTheSamePackWhateverTheJobsAndFollowARenamedImage) {
  ASSERT_EQ(cook_dir(scene_, out_, 4).status, CookResult::Status::Ok);
  move_first_tree(scene_, 1.5);
  CookResult moved = cook_dir(scene_, out_, 4);
  ASSERT_EQ(moved.status, CookResult::Status::Ok) << diags_text(moved);
  for (const cook::TextureReport& t : pack_report(moved, "trees.mpk").texture_details) EXPECT_TRUE(t.cached) << t.name;
  ASSERT_EQ(cook_dir(scene_, dir_ / "fresh", 1, true).status, CookResult::Status::Ok);
  EXPECT_EQ(read_bytes(out_ / "trees.mpk"), read_bytes(dir_ / "fresh" / "trees.mpk")) << "4 jobs from the cache, 1 from scratch";

  // The same leaves under another file name: the pack names the new file, as a fresh cook does.
  fs::rename(dir_ / "src/textures/leaves.png", dir_ / "src/textures/foliage.png");
  std::string mtl;
  {
    std::ifstream f(dir_ / "src/trees.mtl");
    mtl.assign(std::istreambuf_iterator<char>(f), {});
  }
  const size_t at = mtl.find("textures/leaves.png");
  ASSERT_NE(at, std::string::npos) << mtl;
  mtl.replace(at, std::string("textures/leaves.png").size(), "textures/foliage.png");
  write_text(dir_ / "src/trees.mtl", mtl);
  CookResult renamed = cook_dir(scene_, out_, 4);
  ASSERT_EQ(renamed.status, CookResult::Status::Ok) << diags_text(renamed);
  std::set<std::string> names;
  for (const cook::TextureReport& t : pack_report(renamed, "trees.mpk").texture_details) names.insert(t.name);
  EXPECT_EQ(names.count("foliage.png"), 1u);
  EXPECT_EQ(names.count("leaves.png"), 0u);
  ASSERT_EQ(cook_dir(scene_, dir_ / "fresh2", 1, true).status, CookResult::Status::Ok);
  EXPECT_EQ(read_bytes(out_ / "trees.mpk"), read_bytes(dir_ / "fresh2" / "trees.mpk"));
}

TEST_F(SmallScene, AMissingTextureThatAppearsLaterIsCookedIn) {
  const fs::path bark = dir_ / "src/textures/bark.png";
  const std::vector<uint8_t> png = read_bytes(bark);
  ASSERT_FALSE(png.empty());
  fs::remove(bark);
  CookResult without = cook_dir(scene_, out_);
  ASSERT_EQ(without.status, CookResult::Status::Ok) << diags_text(without);
  ASSERT_NE(diags_text(without).find("texture 'textures/bark.png' not found"), std::string::npos) << diags_text(without);
  // Still missing: nothing to do.
  CookResult still = cook_dir(scene_, out_);
  EXPECT_FALSE(pack_report(still, "trees.mpk").cooked);
  // Back: the trees are cooked again, with their bark.
  std::ofstream(bark, std::ios::binary).write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  CookResult with = cook_dir(scene_, out_);
  ASSERT_EQ(with.status, CookResult::Status::Ok) << diags_text(with);
  EXPECT_TRUE(pack_report(with, "trees.mpk").cooked) << "the texture that appeared was not noticed";
  EXPECT_EQ(diags_text(with).find("not found"), std::string::npos) << diags_text(with);
  ASSERT_EQ(cook_dir(scene_, dir_ / "fresh", 1, true).status, CookResult::Status::Ok);
  EXPECT_EQ(read_bytes(out_ / "trees.mpk"), read_bytes(dir_ / "fresh" / "trees.mpk"));
}

TEST_F(SmallScene, InputsAreReadAgainOnlyWhenTheirSizeOrTimeChanged) {
  // Sources an hour old: their size and time are trusted (a file written in the last seconds
  // is always hashed, since a write in the same clock tick would not change its time).
  const auto hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "src"))
    if (e.is_regular_file()) fs::last_write_time(e.path(), hour_ago);
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  const fs::path leaves = dir_ / "src/textures/leaves.png";
  // Touched, same bytes: hashed again, found unchanged, nothing cooked.
  fs::last_write_time(leaves, hour_ago + std::chrono::minutes(5));
  CookResult touched = cook_dir(scene_, out_);
  ASSERT_EQ(touched.status, CookResult::Status::Ok);
  ASSERT_EQ(touched.packs.size(), 4u);
  for (const auto& p : touched.packs) EXPECT_FALSE(p.cooked) << p.file;
  // Other bytes of the same size, with another time: the trees are cooked again.
  auto bytes = read_bytes(leaves);
  const auto size = bytes.size();
  write_png(leaves, 32, 32, [](int x, int) { return x < 16 ? 0xFF10A010u : 0x00000000u; });
  bytes = read_bytes(leaves);
  bytes.resize(size, 0);  // PNG readers ignore what follows IEND
  std::ofstream(leaves, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  fs::last_write_time(leaves, hour_ago + std::chrono::minutes(10));
  CookResult changed = cook_dir(scene_, out_);
  ASSERT_EQ(changed.status, CookResult::Status::Ok) << diags_text(changed);
  std::map<std::string, bool> cooked;
  for (const auto& p : changed.packs) cooked[p.file] = p.cooked;
  ASSERT_EQ(cooked.size(), 4u);
  EXPECT_TRUE(cooked["trees.mpk"]);
  EXPECT_FALSE(cooked["static.mpk"]);
  // And the stamp is what is trusted, as make trusts it: other bytes with the recorded size and
  // time are not read (so not noticed) until the time moves.
  bytes.back() ^= 0xFF;
  std::ofstream(leaves, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  fs::last_write_time(leaves, hour_ago + std::chrono::minutes(10));
  CookResult stamped = cook_dir(scene_, out_);
  ASSERT_EQ(stamped.status, CookResult::Status::Ok);
  ASSERT_EQ(stamped.packs.size(), 4u);
  for (const auto& p : stamped.packs) EXPECT_FALSE(p.cooked) << p.file;
}

// A source written while a cook runs may have been read before or after the write, so what
// its pack holds is not known: its stamp matches no file, and the next cook cooks the pack
// again whatever the file's bytes are then. What decides is the inode's change time, which a
// write sets to when it happened even where the modification time is kept (cp -p, rsync -a).
TEST(CookCache, AnInputWrittenAfterTheCookBeganIsStampedAsNotWhatWasRead) {
  const fs::path dir = test_dir();
  const auto hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
  const fs::path before = dir / "before.obj", future = dir / "future.obj", during = dir / "during.obj",
                 kept_time = dir / "kept_time.obj";
  write_text(before, "v 0 0 0\n");
  fs::last_write_time(before, hour_ago);
  write_text(future, "v 1 0 0\n");
  fs::last_write_time(future, fs::file_time_type::clock::now() + std::chrono::hours(1));  // touch -d
  const int64_t start = cook::files_clock_now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // past a coarse clock's tick
  write_text(during, "v 2 0 0\n");
  write_text(kept_time, "v 3 0 0\n");
  fs::last_write_time(kept_time, hour_ago);  // a copy that keeps its source's time
  std::vector<cook::InputStamp> stamps = cook::hash_inputs({before, future, during, kept_time}, start);
  ASSERT_EQ(stamps.size(), 4u);
  std::map<std::string, std::string> hash;
  for (const auto& s : stamps) hash[fs::path(s.path).filename().string()] = s.hash;
  EXPECT_EQ(hash["during.obj"], cook::kNotWhatWasRead);
  EXPECT_EQ(hash["kept_time.obj"], cook::kNotWhatWasRead);
  EXPECT_NE(hash["before.obj"], cook::kNotWhatWasRead);
  EXPECT_NE(hash["future.obj"], cook::kNotWhatWasRead) << "a time set into the future is no write during the cook";
  EXPECT_FALSE(hash["before.obj"].empty());
  // Such a stamp holds for no file: the next cook's check finds its pack out of date.
  for (auto& s : stamps) {
    std::vector<cook::InputStamp> one{s};
    EXPECT_EQ(cook::inputs_unchanged(one, nullptr), s.hash != cook::kNotWhatWasRead) << s.path;
  }
}

// And in a whole cook: sources written before it began, even one whose time is in the future,
// leave nothing to cook the next time.
TEST_F(SmallScene, SourcesWrittenBeforeTheCookBeganAreTrustedByTheNext) {
  const auto hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "src"))
    if (e.is_regular_file()) fs::last_write_time(e.path(), hour_ago);
  fs::last_write_time(dir_ / "src/textures/leaves.png", fs::file_time_type::clock::now() + std::chrono::hours(1));
  ASSERT_EQ(cook_dir(scene_, out_, 1, true).status, CookResult::Status::Ok);
  CookResult next = cook_dir(scene_, out_);
  ASSERT_EQ(next.status, CookResult::Status::Ok) << diags_text(next);
  for (const auto& p : next.packs) EXPECT_FALSE(p.cooked) << p.file;
}

TEST_F(SmallScene, APackCutShortIsCookedAgain) {
  // What an unsynced write may leave after a machine crash: the header, not the rest.
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  fs::resize_file(out_ / "static.mpk", fs::file_size(out_ / "static.mpk") / 2);
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  EXPECT_TRUE(pack_report(r, "static.mpk").cooked) << "the pack cut short was trusted";
  EXPECT_TRUE(pack::Pack::open(out_ / "static.mpk").ok());
}

TEST_F(SmallScene, OpaqueGeometryKeepsItsVertexCacheOrderWhateverTheOverdrawThreshold) {
  // The overdraw threshold is for cutout and blended geometry; the static group here is opaque.
  auto cook_with = [&](float threshold, const char* dir) {
    cook::CookSettings st;
    st.input = scene_;
    st.out_dir = dir_ / dir;
    st.overdraw_threshold = threshold;
    return cook::cook(st).status;
  };
  ASSERT_EQ(cook_with(1.0f, "t100"), CookResult::Status::Ok);
  ASSERT_EQ(cook_with(1.5f, "t150"), CookResult::Status::Ok);
  EXPECT_EQ(read_bytes(dir_ / "t100/static.mpk"), read_bytes(dir_ / "t150/static.mpk"));
}

TEST_F(SmallScene, ADeletedPackIsCookedAgain) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  fs::remove(out_ / "balloon.mpk");
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  EXPECT_TRUE(pack_report(r, "balloon.mpk").cooked);
  EXPECT_TRUE(pack::Pack::open(out_ / "balloon.mpk").ok());
}

TEST_F(SmallScene, ABadInputLeavesThePreviousPacksWhole) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  std::map<std::string, std::vector<uint8_t>> before;
  for (const auto& e : fs::recursive_directory_iterator(out_))
    if (e.is_regular_file()) before[e.path().lexically_relative(out_).string()] = read_bytes(e.path());
  ASSERT_GT(before.size(), 4u) << "the packs, the cook cache and the texture cache";
  // Break the trees' OBJ and the static OBJ: nothing may be written.
  write_text(dir_ / "src/trees.obj", "v 0 0 0\nf 1 2 3\n");
  std::ofstream(dir_ / "src/static.obj", std::ios::app) << "f 1 2 99999\n";
  CookResult r = cook_dir(scene_, out_);
  EXPECT_EQ(r.status, CookResult::Status::BadInput);
  EXPECT_NE(diags_text(r).find("trees.obj:2: error"), std::string::npos) << diags_text(r);
  std::map<std::string, std::vector<uint8_t>> after;
  for (const auto& e : fs::recursive_directory_iterator(out_))
    if (e.is_regular_file()) after[e.path().lexically_relative(out_).string()] = read_bytes(e.path());
  EXPECT_EQ(before, after);
}

TEST_F(SmallScene, AnOutputFolderThatIsAFileIsAnOutputError) {
  write_text(dir_ / "blocker", "not a folder");
  CookResult r = cook_dir(scene_, dir_ / "blocker");
  EXPECT_EQ(r.status, CookResult::Status::OutputError);
}

TEST(SceneDescription, ErrorsNameTheFileAndThePlace) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "syntax.json", "{\n  \"format\": \"meadow-scene\",\n  \"version\": 1,\n  oops\n}\n");
  CookResult r = cook_dir(d / "syntax.json", d / "out");
  EXPECT_EQ(r.status, CookResult::Status::BadInput);
  EXPECT_NE(diags_text(r).find("syntax.json:4: error: syntax error"), std::string::npos) << diags_text(r);

  write_text(d / "obj.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(d / "proto.json", R"({"format": "meadow-scene", "version": 1, "groups": {
    "static": {"sources": ["obj.obj"]},
    "trees": {"prototypes": [{"name": "pine", "source": "obj.obj"}],
              "instances": [{"prototype": "oak", "position": [0, 0, 0]}]}},
    "lights": [{"type": "area", "position": [0, 0, 0]},
               {"type": "sun", "direction": [0, -1, 0], "night_only": true},
               {"type": "point", "position": [0, 2, 0], "night_only": "yes"}],
    "tour": {"waypoints": [{"position": [0, 0, 0], "target": [1, 0, 0]}]}})");
  r = cook_dir(d / "proto.json", d / "out");
  EXPECT_EQ(r.status, CookResult::Status::BadInput);
  const std::string t = diags_text(r);
  EXPECT_NE(t.find("at /groups/trees/instances/0/prototype: no prototype named 'oak'"), std::string::npos) << t;
  EXPECT_NE(t.find("at /lights/0/type: unsupported light type 'area'"), std::string::npos) << t;
  EXPECT_NE(t.find("at /lights/1/night_only: a sun cannot be night only"), std::string::npos) << t;
  EXPECT_NE(t.find("at /lights/2/night_only: expected true or false"), std::string::npos) << t;
  EXPECT_NE(t.find("at /tour/waypoints: a tour needs at least two waypoints"), std::string::npos) << t;

  write_text(d / "version.json", R"({"format": "meadow-scene", "version": 7, "groups": {}})");
  r = cook_dir(d / "version.json", d / "out");
  EXPECT_NE(diags_text(r).find("schema version 7 is not supported"), std::string::npos) << diags_text(r);
}

TEST(TourBake, PassesThroughWaypointsAtConstantSpeed) {
  std::vector<cook::WaypointDesc> wps = {{{0, 5, 0}, {0, 0, 0}}, {{10, 5, 0}, {0, 0, 0}}, {{10, 5, 10}, {0, 0, 0}}};
  auto s = cook::bake_tour(wps, 2.0f, 0.25f);
  ASSERT_GT(s.size(), 40u);
  EXPECT_FLOAT_EQ(s.front().position[0], 0.0f);
  EXPECT_NEAR(s.back().position[0], 10.0f, 1e-4f);
  EXPECT_NEAR(s.back().position[2], 10.0f, 1e-4f);
  bool passes_middle = false;
  for (const auto& t : s) passes_middle |= std::abs(t.position[0] - 10) < 0.05f && std::abs(t.position[2]) < 0.05f;
  EXPECT_TRUE(passes_middle);
  for (size_t i = 1; i < s.size(); ++i) {
    const float step = std::hypot(s[i].position[0] - s[i - 1].position[0], s[i].position[2] - s[i - 1].position[2]);
    EXPECT_LE(step, 0.25f + 1e-3f);
    EXPECT_NEAR(s[i].time - s[i - 1].time, (s[i].arc_length - s[i - 1].arc_length) / 2.0f, 1e-4f);
  }
}

namespace {
// A curved grid as Blender writes OBJ: v, vt and vn lists, faces v/vt/vn, with the vt and vn
// lists in the order given (a permutation of their natural order) and the faces renumbered
// to match.
std::string grid_obj(const std::vector<size_t>& vt_order, const std::vector<size_t>& vn_order) {
  const int n = 6;
  std::vector<size_t> vt_at(vt_order.size()), vn_at(vn_order.size());
  for (size_t k = 0; k < vt_order.size(); ++k) vt_at[vt_order[k]] = k;
  for (size_t k = 0; k < vn_order.size(); ++k) vn_at[vn_order[k]] = k;
  std::string o = "o Grid\n";
  char line[128];
  auto at = [&](int i, int j) { return size_t(j * (n + 1) + i); };
  auto pos = [&](size_t k) {
    const float x = float(k % (n + 1)) / n * 4, z = float(k / (n + 1)) / n * 4;
    return glm::vec3(x, 0.3f * std::sin(x) * std::cos(z), z);
  };
  for (size_t k = 0; k < vt_order.size(); ++k) {
    const glm::vec3 p = pos(k);
    std::snprintf(line, sizeof line, "v %.6f %.6f %.6f\n", p.x, p.y, p.z);
    o += line;
  }
  for (size_t k : vt_order) {
    std::snprintf(line, sizeof line, "vt %.6f %.6f\n", double(k % (n + 1)) / n, double(k / (n + 1)) / n);
    o += line;
  }
  for (size_t k : vn_order) {
    const glm::vec3 p = pos(k);
    const glm::vec3 nrm = glm::normalize(glm::vec3(-0.3f * std::cos(p.x) * std::cos(p.z), 1.0f, 0.3f * std::sin(p.x) * std::sin(p.z)));
    std::snprintf(line, sizeof line, "vn %.4f %.4f %.4f\n", nrm.x, nrm.y, nrm.z);
    o += line;
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      for (const auto& tri : {std::array<size_t, 3>{at(i, j), at(i, j + 1), at(i + 1, j + 1)},
                              std::array<size_t, 3>{at(i, j), at(i + 1, j + 1), at(i + 1, j)}}) {
        o += "f";
        for (size_t v : tri) o += " " + std::to_string(v + 1) + "/" + std::to_string(vt_at[v] + 1) + "/" + std::to_string(vn_at[v] + 1);
        o += "\n";
      }
  return o;
}
}  // namespace

TEST(ModelCook, TheOrderOfAnObjsAttributeListsDoesNotChangeThePack) {
  fs::path d = test_dir();
  fs::remove_all(d);
  std::vector<size_t> natural(49), vt_shuffled, vn_shuffled;
  for (size_t k = 0; k < natural.size(); ++k) natural[k] = k;
  vt_shuffled = vn_shuffled = natural;
  // Fixed permutations (as another run of an exporter might list them).
  for (size_t k = 0; k < natural.size(); ++k) {
    std::swap(vt_shuffled[k], vt_shuffled[(k * 17 + 5) % natural.size()]);
    std::swap(vn_shuffled[k], vn_shuffled[(k * 29 + 11) % natural.size()]);
  }
  ASSERT_NE(vt_shuffled, natural);
  ASSERT_NE(vn_shuffled, natural);
  write_text(d / "a" / "grid.obj", grid_obj(natural, natural));
  write_text(d / "b" / "grid.obj", grid_obj(vt_shuffled, vn_shuffled));
  ASSERT_NE(read_bytes(d / "a" / "grid.obj"), read_bytes(d / "b" / "grid.obj"));
  CookResult a = cook_dir(d / "a" / "grid.obj", d / "a" / "out");
  CookResult b = cook_dir(d / "b" / "grid.obj", d / "b" / "out");
  ASSERT_EQ(a.status, CookResult::Status::Ok) << diags_text(a);
  ASSERT_EQ(b.status, CookResult::Status::Ok) << diags_text(b);
  EXPECT_EQ(lod0_triangles(open_pack(d / "a" / "out/model.mpk")), 72u);
  EXPECT_EQ(read_bytes(d / "a" / "out/model.mpk"), read_bytes(d / "b" / "out/model.mpk"));
}

namespace {
struct Corner {
  glm::vec3 p;
  glm::vec2 uv;
  glm::vec3 n;
};
using Tri = std::array<Corner, 3>;

// A UV sphere's triangles: flat (each face its own normal, as Blender writes a flat-shaded
// mesh) or smooth (each corner the sphere's normal there).
std::vector<Tri> sphere_tris(bool flat) {
  const int seg = 10, rings = 6;
  auto corner = [&](int i, int j) {
    const float u = float(i) / seg, v = float(j) / rings;
    const float th = u * 6.2831853f, ph = v * 3.14159265f;
    const glm::vec3 n(std::sin(ph) * std::cos(th), std::cos(ph), std::sin(ph) * std::sin(th));
    return Corner{n * 2.0f + glm::vec3(0, 3, 0), glm::vec2(u, v), n};
  };
  std::vector<Tri> out;
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < seg; ++i) {
      const Corner a = corner(i, j), b = corner(i + 1, j), c = corner(i + 1, j + 1), d = corner(i, j + 1);
      for (Tri t : {Tri{a, b, c}, Tri{a, c, d}}) {
        if (glm::length(glm::cross(t[1].p - t[0].p, t[2].p - t[0].p)) < 1e-6f) continue;  // at a pole
        if (flat) {
          const glm::vec3 fn = glm::normalize(glm::cross(t[2].p - t[0].p, t[1].p - t[0].p));
          for (Corner& k : t) k.n = fn;
        }
        out.push_back(t);
      }
    }
  return out;
}

// The triangles as OBJ, with the v, vt and vn lists each in an order of its own and the faces
// in another, each face starting at another of its corners (the winding kept): seed 0 writes
// everything in its natural order. Without `normals` no vn is written (the cooker computes them).
std::string shuffled_obj(const std::vector<Tri>& tris, uint32_t seed, bool normals) {
  std::mt19937 rng(seed);
  auto permutation = [&](size_t n) {
    std::vector<size_t> p(n);
    std::iota(p.begin(), p.end(), size_t(0));
    if (seed != 0)
      for (size_t k = n; k > 1; --k) std::swap(p[k - 1], p[rng() % k]);
    return p;
  };
  // Each list holds its distinct values; `at` maps a value's first index to its place.
  auto list = [&](auto get) {
    std::vector<std::decay_t<decltype(get(tris[0][0]))>> values;
    std::vector<std::array<size_t, 3>> index(tris.size());
    for (size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const auto v = get(tris[t][k]);
        auto it = std::find(values.begin(), values.end(), v);
        index[t][k] = size_t(it - values.begin());
        if (it == values.end()) values.push_back(v);
      }
    const std::vector<size_t> order = permutation(values.size());  // place -> value
    std::vector<size_t> place(values.size());
    for (size_t k = 0; k < order.size(); ++k) place[order[k]] = k;
    for (auto& tri : index)
      for (size_t& i : tri) i = place[i];
    return std::pair{std::move(values), std::pair{order, index}};
  };
  const auto [ps, pi] = list([](const Corner& c) { return c.p; });
  const auto [uvs, ui] = list([](const Corner& c) { return c.uv; });
  const auto [ns, ni] = list([](const Corner& c) { return c.n; });
  std::string o = "o Shape\n";
  char line[160];
  for (size_t k : pi.first) {
    std::snprintf(line, sizeof line, "v %.6f %.6f %.6f\n", ps[k].x, ps[k].y, ps[k].z);
    o += line;
  }
  for (size_t k : ui.first) {
    std::snprintf(line, sizeof line, "vt %.6f %.6f\n", uvs[k].x, uvs[k].y);
    o += line;
  }
  if (normals)
    for (size_t k : ni.first) {
      std::snprintf(line, sizeof line, "vn %.4f %.4f %.4f\n", ns[k].x, ns[k].y, ns[k].z);
      o += line;
    }
  for (size_t t : permutation(tris.size())) {
    const size_t start = seed == 0 ? 0 : rng() % 3;
    o += "f";
    for (size_t k = 0; k < 3; ++k) {
      const size_t c = (start + k) % 3;
      o += " " + std::to_string(pi.second[t][c] + 1) + "/" + std::to_string(ui.second[t][c] + 1);
      if (normals) o += "/" + std::to_string(ni.second[t][c] + 1);
    }
    o += "\n";
  }
  return o;
}
}  // namespace

// Blender's OBJ writer lists the same faces in another order from one export to the next; the
// pack is a function of the geometry (#28): the order of the faces, of each face's corners and of
// the v, vt and vn lists changes nothing, flat-shaded, smooth, or with the normals computed.
TEST(ModelCook, TheOrderOfAnObjsFacesAndListsDoesNotChangeThePack) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  for (const auto& [name, flat, normals] : {std::tuple{"flat", true, true}, std::tuple{"smooth", false, true},
                                            std::tuple{"computed", false, false}}) {
    const std::vector<Tri> tris = sphere_tris(flat);
    std::vector<uint8_t> first;
    for (uint32_t seed : {0u, 1u, 2u}) {
      const fs::path dir = d / name / std::to_string(seed);
      const std::string obj = shuffled_obj(tris, seed, normals);
      if (seed != 0) {
        ASSERT_NE(obj, shuffled_obj(tris, 0, normals)) << name;
      }
      write_text(dir / "shape.obj", obj);
      const CookResult r = cook_dir(dir / "shape.obj", dir / "out");
      ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
      const std::vector<uint8_t> bytes = read_bytes(dir / "out/model.mpk");
      if (seed == 0) {
        EXPECT_EQ(lod0_triangles(open_pack(dir / "out/model.mpk")), tris.size()) << name;
        first = bytes;
      } else {
        EXPECT_EQ(bytes, first) << name << " shuffled with seed " << seed;
      }
    }
  }
}

// The same of the default scene's balloon as exported: its faces shuffled within each object and
// each face's corners turned.
TEST(ModelCook, TheBalloonsPackDoesNotDependOnTheOrderOfItsFaces) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  const fs::path src = fs::path(MEADOW_SOURCE_DIR) / "assets_src/countryside";
  std::vector<std::string> lines;
  {
    std::ifstream in(src / "rig_balloon.obj");
    ASSERT_TRUE(in) << src / "rig_balloon.obj";
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  std::mt19937 rng(7);
  std::vector<std::string> shuffled;
  std::vector<std::string> faces;
  auto flush = [&] {
    for (size_t k = faces.size(); k > 1; --k) std::swap(faces[k - 1], faces[rng() % k]);
    for (std::string& f : faces) {
      std::istringstream s(f.substr(2));
      std::vector<std::string> c{std::istream_iterator<std::string>(s), {}};
      std::rotate(c.begin(), c.begin() + long(rng() % c.size()), c.end());
      std::string out = "f";
      for (const std::string& k : c) out += " " + k;
      shuffled.push_back(out);
    }
    faces.clear();
  };
  for (const std::string& l : lines) {
    if (l.rfind("f ", 0) == 0) {
      faces.push_back(l);
      continue;
    }
    flush();
    shuffled.push_back(l);
  }
  flush();
  ASSERT_EQ(shuffled.size(), lines.size());
  ASSERT_NE(shuffled, lines);
  for (const char* dir : {"a", "b"}) {
    fs::create_directories(d / dir);
    fs::copy(src / "rig_balloon.mtl", d / dir / "rig_balloon.mtl");
    fs::copy(src / "textures", d / dir / "textures", fs::copy_options::recursive);
  }
  std::string a, b;
  for (const std::string& l : lines) a += l + "\n";
  for (const std::string& l : shuffled) b += l + "\n";
  write_text(d / "a/rig_balloon.obj", a);
  write_text(d / "b/rig_balloon.obj", b);
  const CookResult ra = cook_dir(d / "a/rig_balloon.obj", d / "a/out"), rb = cook_dir(d / "b/rig_balloon.obj", d / "b/out");
  ASSERT_EQ(ra.status, CookResult::Status::Ok) << diags_text(ra);
  ASSERT_EQ(rb.status, CookResult::Status::Ok) << diags_text(rb);
  EXPECT_EQ(read_bytes(d / "a/out/model.mpk"), read_bytes(d / "b/out/model.mpk"));
}

TEST(ModelCook, AModelGetsAModelPackAndAFramingScene) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "ball.obj", sphere_obj("Ball", "None", 2, 0, 0, 0, 16, 8, 1));
  CookResult r = cook_dir(d / "ball.obj", d / "out");
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  pack::Pack model = open_pack(d / "out/model.mpk");
  pack::Pack sc = open_pack(d / "out/scene.mpk");
  EXPECT_EQ(model.kind(), pack::PackKind::Model);
  EXPECT_EQ(lod0_triangles(model), 16u * 8u * 2u);
  const pack::SceneSettings* set = sc.single<pack::SceneSettings>();
  ASSERT_NE(set, nullptr);
  const float dist = std::hypot(set->camera_position[0], set->camera_position[1], set->camera_position[2]);
  EXPECT_GT(dist, 2.0f);
  EXPECT_LT(dist, 20.0f);
  EXPECT_EQ(sc.table<pack::Light>().size(), 1u);
  EXPECT_GT(sc.table<pack::TourSample>().size(), 10u);
}

TEST(ModelCook, AnotherModelOrOtherSettingsIntoTheSameFolderAreCooked) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "ball.obj", sphere_obj("Ball", "None", 2, 0, 0, 0, 16, 8, 1));
  write_text(d / "small.obj", sphere_obj("Small", "None", 1, 0, 0, 0, 8, 4, 1));
  ASSERT_EQ(cook_dir(d / "ball.obj", d / "out").status, CookResult::Status::Ok);
  CookResult same = cook_dir(d / "ball.obj", d / "out");
  ASSERT_EQ(same.status, CookResult::Status::Ok) << diags_text(same);
  ASSERT_EQ(same.packs.size(), 2u) << "model.mpk and scene.mpk";
  for (const auto& p : same.packs) EXPECT_FALSE(p.cooked) << p.file;
  CookResult other = cook_dir(d / "small.obj", d / "out");
  ASSERT_EQ(other.status, CookResult::Status::Ok) << diags_text(other);
  ASSERT_EQ(other.packs.size(), 2u);
  for (const auto& p : other.packs) EXPECT_TRUE(p.cooked) << p.file;
  EXPECT_EQ(lod0_triangles(open_pack(d / "out/model.mpk")), 8u * 4u * 2u);
  cook::CookSettings st;
  st.input = d / "small.obj";
  st.out_dir = d / "out";
  st.compress = false;
  CookResult raw = cook::cook(st);
  ASSERT_EQ(raw.status, CookResult::Status::Ok);
  ASSERT_EQ(raw.packs.size(), 2u);
  for (const auto& p : raw.packs) EXPECT_TRUE(p.cooked) << p.file << ": other settings, other packs";
}

TEST(ModelCook, NoCompressStoresRawChunks) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "ball.obj", sphere_obj("Ball", "None", 2, 0, 0, 0, 16, 8, 1));
  cook::CookSettings st;
  st.input = d / "ball.obj";
  st.out_dir = d / "out";
  st.compress = false;
  ASSERT_EQ(cook::cook(st).status, CookResult::Status::Ok);
  pack::Pack model = open_pack(d / "out/model.mpk");
  ASSERT_FALSE(model.chunks().empty());
  for (const auto& e : model.chunks()) EXPECT_EQ(e.codec, uint16_t(pack::Codec::Raw));
}

TEST(ModelCook, AModelIsOneTileEvenAcrossTheOrigin) {
  // A quad whose two triangles lie either side of x = 0 and z = 0: one tile, four vertices.
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "quad.obj",
             "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvn 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
             "f 1/1/1 3/3/1 2/2/1\nf 1/1/1 4/4/1 3/3/1\n");
  CookResult r = cook_dir(d / "quad.obj", d / "out");
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  const cook::PackReport& model = pack_report(r, "model.mpk");
  EXPECT_EQ(model.geometry.vertices, 4u);
  EXPECT_EQ(model.geometry.batches, 1u);
  EXPECT_DOUBLE_EQ(model.geometry.acmr, 2.0);
}

namespace {
// A smooth colour texture with some fine detail, as painted or baked textures are.
std::vector<uint8_t> painted(uint32_t n) {
  std::vector<uint8_t> rgba(size_t(n) * n * 4);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      uint8_t* p = &rgba[(size_t(y) * n + x) * 4];
      p[0] = uint8_t(60 + 120 * x / n);
      p[1] = uint8_t(140 + 60 * y / n + ((x * 7 + y * 3) % 5));
      p[2] = uint8_t(40 + ((x ^ y) & 7));
      p[3] = 255;
    }
  return rgba;
}
}  // namespace

TEST(TextureCook, ATextureLargerThan4096PixelsIsAWarningThatNamesIt) {
  const fs::path d = test_dir();
  fs::create_directories(d);
  write_png(d / "huge.png", 4100, 2, [](int, int) { return 0xFF336699u; });
  write_png(d / "fine.png", 4096, 2, [](int, int) { return 0xFF336699u; });
  cook::Diagnostics diags;
  std::vector<uint8_t> rgba;
  uint32_t w = 0, h = 0;
  int channels = 0;
  cook::TextureRef fine;
  fine.path = d / "fine.png";
  ASSERT_TRUE(cook::decode_image(fine, rgba, w, h, channels, diags));
  EXPECT_TRUE(diags.items().empty());
  cook::TextureRef huge;
  huge.path = d / "huge.png";
  ASSERT_TRUE(cook::decode_image(huge, rgba, w, h, channels, diags)) << "a warning, not an error";
  ASSERT_EQ(diags.items().size(), 1u);
  EXPECT_NE(diags.items()[0].format().find("huge.png: warning: texture is 4100x2, larger than 4096 px"), std::string::npos)
      << diags.items()[0].format();
}

TEST(TextureEncode, OpaqueColourBecomesBc1EightTimesSmallerAndKeepsItsLook) {
  cook::CookedTexture t = cook::cook_texture("painted", painted(64), 64, 64, cook::TextureUsage::Color, {});
  const uint64_t rgba8 = t.bytes();
  const std::vector<uint8_t> top = t.mips[0];
  cook::encode_texture(t, {});
  EXPECT_EQ(t.format, uint8_t(pack::TextureFormat::BC1));
  EXPECT_EQ(t.quality.rgba8_bytes, rgba8);
  EXPECT_GE(double(rgba8) / double(t.bytes()), 7.5);  // 1x1 and 2x2 mips still take a block
  EXPECT_GE(t.quality.psnr_db, 36.0);
  ASSERT_EQ(t.mips.size(), 7u);
  EXPECT_EQ(t.mips[0].size(), 16u * 16u * 8u);
  EXPECT_EQ(t.mips[6].size(), 8u) << "the 1x1 mip is one block";
  // The figure is the decoded mip's, which is what the GPU shows.
  std::vector<uint8_t> shown;
  ASSERT_TRUE(pack::decode_texels(pack::TextureFormat::BC1, 64, 64, t.mips[0], shown));
  double se = 0;
  for (size_t i = 0; i < shown.size(); i += 4)
    for (int c = 0; c < 3; ++c) se += std::pow(double(shown[i + size_t(c)]) - double(top[i + size_t(c)]), 2);
  EXPECT_NEAR(10 * std::log10(255.0 * 255.0 / (se / double(64 * 64 * 3))), t.quality.psnr_db, 1e-6);
}

TEST(TextureEncode, OurDecoderReadsSquishBlocksAsSquishDoes) {
  std::vector<uint8_t> rgba = painted(16);
  for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = uint8_t(i * 13);  // varied alpha for BC3
  for (pack::TextureFormat f : {pack::TextureFormat::BC1, pack::TextureFormat::BC3}) {
    const std::vector<uint8_t> blocks = cook::encode_blocks(rgba, 16, 16, f);
    std::vector<uint8_t> ours, theirs(rgba.size());
    ASSERT_TRUE(pack::decode_texels(f, 16, 16, blocks, ours));
    squish::DecompressImage(theirs.data(), 16, 16, blocks.data(), f == pack::TextureFormat::BC1 ? squish::kDxt1 : squish::kDxt5);
    const int channels = f == pack::TextureFormat::BC1 ? 3 : 4;
    int worst = 0;
    for (size_t i = 0; i < ours.size(); i += 4)
      for (int c = 0; c < channels; ++c) worst = std::max(worst, std::abs(int(ours[i + size_t(c)]) - int(theirs[i + size_t(c)])));
    EXPECT_EQ(worst, 0) << pack::texture_format_name(uint8_t(f));
  }
  // libsquish 1.15 encodes BC4 and BC5 but its decoder reads them as BC1: check against the
  // source instead. Red and green are smooth ramps here, which eight levels a block follow.
  for (pack::TextureFormat f : {pack::TextureFormat::BC4, pack::TextureFormat::BC5}) {
    std::vector<uint8_t> ours;
    ASSERT_TRUE(pack::decode_texels(f, 16, 16, cook::encode_blocks(rgba, 16, 16, f), ours));
    const int channels = f == pack::TextureFormat::BC4 ? 1 : 2;
    int worst = 0;
    for (size_t i = 0; i < ours.size(); i += 4) {
      for (int c = 0; c < channels; ++c) worst = std::max(worst, std::abs(int(ours[i + size_t(c)]) - int(rgba[i + size_t(c)])));
      EXPECT_EQ(ours[i + 2], 0);
      EXPECT_EQ(ours[i + 3], 255);
    }
    EXPECT_LE(worst, 3) << pack::texture_format_name(uint8_t(f));
  }
}

TEST(TextureEncode, CutoutMipsKeepExactlyTheirAlphaTestCoverage) {
  // Soft-edged leaves on a card: many texels sit near the cutoff, where a general alpha fit
  // would move them across it.
  const uint32_t n = 64;
  std::vector<uint8_t> rgba(size_t(n) * n * 4);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      uint8_t* p = &rgba[(size_t(y) * n + x) * 4];
      const float d = std::hypot(float(x % 16) - 7.5f, float(y % 16) - 7.5f);
      p[0] = 50, p[1] = 150, p[2] = 40;
      p[3] = uint8_t(std::clamp(255.0f - 30.0f * (d - 3.0f), 0.0f, 255.0f));
    }
  cook::TextureOptions opt;
  opt.cutout = true;
  cook::CookedTexture t = cook::cook_texture("leaves", rgba, n, n, cook::TextureUsage::Color, opt);
  const std::vector<std::vector<uint8_t>> plain = t.mips;
  cook::encode_texture(t, {});
  ASSERT_EQ(t.format, uint8_t(pack::TextureFormat::BC3));
  ASSERT_EQ(t.mips.size(), plain.size());
  ASSERT_EQ(size_t(t.mip_count), t.mips.size());
  ASSERT_EQ(t.mip_count, 7u) << "64 down to 1";
  for (uint32_t level = 0; level < t.mip_count; ++level) {
    const uint32_t s = pack::mip_extent(n, level);
    std::vector<uint8_t> shown;
    ASSERT_TRUE(pack::decode_texels(pack::TextureFormat::BC3, s, s, t.mips[level], shown));
    EXPECT_EQ(cook::alpha_coverage(shown, 0.5f), cook::alpha_coverage(plain[level], 0.5f)) << "mip " << level;
  }
  EXPECT_EQ(t.quality.max_coverage_error, 0.0);
}

TEST(TextureEncode, NormalMapsBecomeBc5AndNoiseBelowTheFloorStaysRgba8) {
  std::vector<uint8_t> flat(32 * 32 * 4);
  for (size_t i = 0; i < flat.size(); i += 4) flat[i] = 128, flat[i + 1] = 128, flat[i + 2] = 255, flat[i + 3] = 255;
  cook::CookedTexture normal = cook::cook_texture("n", flat, 32, 32, cook::TextureUsage::Normal, {});
  cook::encode_texture(normal, {});
  EXPECT_EQ(normal.format, uint8_t(pack::TextureFormat::BC5));

  // White noise: no 4x4 block has two colours that explain it, so BC1 loses more than the floor.
  std::vector<uint8_t> noise(64 * 64 * 4);
  uint32_t state = 12345;
  for (size_t i = 0; i < noise.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    noise[i] = i % 4 == 3 ? 255 : uint8_t(state >> 24);
  }
  cook::CookedTexture t = cook::cook_texture("noise", noise, 64, 64, cook::TextureUsage::Color, {});
  const std::vector<uint8_t> top = t.mips[0];
  cook::encode_texture(t, {});
  EXPECT_EQ(t.format, uint8_t(pack::TextureFormat::RGBA8));
  EXPECT_EQ(t.quality.fit, "cluster") << "the thorough fit was tried before giving up";
  EXPECT_LT(t.quality.psnr_db, 36.0);
  EXPECT_NE(t.quality.kept_rgba8.find("under the 36.0 dB floor"), std::string::npos) << t.quality.kept_rgba8;
  EXPECT_EQ(t.mips[0], top) << "kept as it was";

  cook::CookedTexture raw = cook::cook_texture("painted", painted(32), 32, 32, cook::TextureUsage::Color, {});
  cook::EncodeOptions off;
  off.compress = false;
  cook::encode_texture(raw, off);
  EXPECT_EQ(raw.format, uint8_t(pack::TextureFormat::RGBA8));
}

// An OBJ model's open sheet (a roof) is drawn from both sides, as Blender draws it; a closed box
// keeps back-face culling; the report says which materials were made double-sided.
TEST(Sidedness, AnObjsOpenSheetCooksDoubleSidedAndAClosedBoxDoesNot) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "m.mtl", "newmtl Box\nKd 0.8 0.8 0.8\nnewmtl Roof\nKd 0.6 0.1 0.1\n");
  write_text(d / "m.obj",
             "mtllib m.mtl\n"
             "o Box\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nusemtl Box\n"
             "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
             "o Roof\nv 0 2 0\nv 1 2 0\nv 1 2.5 1\nv 0 2.5 1\nusemtl Roof\nf 9 10 11 12\n");
  const CookResult r = cook_dir(d / "m.obj", d / "out");
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  pack::Pack p = open_pack(d / "out" / "model.mpk");
  int seen = 0;
  for (const pack::Material& m : p.table<pack::Material>()) {
    const std::string name(p.string(m.name));
    if (name == "Box") {
      EXPECT_FALSE(m.flags & pack::kMaterialDoubleSided);
      ++seen;
    }
    if (name == "Roof") {
      EXPECT_TRUE(m.flags & pack::kMaterialDoubleSided);
      ++seen;
    }
  }
  EXPECT_EQ(seen, 2);
  const auto model = std::find_if(r.packs.begin(), r.packs.end(), [](const auto& k) { return k.file == "model.mpk"; });
  ASSERT_NE(model, r.packs.end());
  const auto& notes = model->notes;
  auto noted = [&](const std::string& what) { return std::find(notes.begin(), notes.end(), what) != notes.end(); };
  EXPECT_TRUE(noted("material 'Roof': drawn double-sided (an open surface uses it)"));
  EXPECT_FALSE(noted("material 'Box': drawn double-sided (an open surface uses it)"));
}

// Smoke and fire: scene.json's emitters reach the scene pack, in an optional chunk (a reader
// from before them skips it); a scene without them has none.
TEST_F(SmallScene, EmittersTravelToTheScenePackInAnOptionalChunk) {
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  {
    pack::Pack plain = open_pack(out_ / "scene.mpk");
    EXPECT_TRUE(plain.table<pack::Emitter>().empty());
    for (const pack::ChunkEntry& e : plain.chunks()) EXPECT_NE(e.kind, uint32_t(pack::ChunkKind::Emitters));
  }
  nlohmann::json j = read_json(scene_);
  j["emitters"] = nlohmann::json::parse(R"([
    {"name": "Chimney", "kind": "smoke", "position": [11, 4, 3]},
    {"name": "Campfire", "kind": "fire", "position": [-12, 0.1, -4], "rate": 2, "size": 0.5}])");
  write_json(scene_, j);
  ASSERT_EQ(cook_dir(scene_, out_).status, CookResult::Status::Ok);
  pack::Pack sc = open_pack(out_ / "scene.mpk");
  auto emitters = sc.table<pack::Emitter>();
  ASSERT_EQ(emitters.size(), 2u);
  EXPECT_EQ(sc.string(emitters[0].name), "Chimney");
  EXPECT_EQ(emitters[0].kind, uint8_t(pack::EmitterKind::Smoke));
  EXPECT_EQ(glm::vec3(emitters[0].position[0], emitters[0].position[1], emitters[0].position[2]), glm::vec3(11, 4, 3));
  EXPECT_EQ(emitters[0].rate, 1.0f);
  EXPECT_EQ(emitters[0].size, 1.0f);
  EXPECT_EQ(sc.string(emitters[1].name), "Campfire");
  EXPECT_EQ(emitters[1].kind, uint8_t(pack::EmitterKind::Fire));
  EXPECT_EQ(emitters[1].rate, 2.0f);
  EXPECT_EQ(emitters[1].size, 0.5f);
  for (const pack::ChunkEntry& e : sc.chunks()) {
    if (e.kind == uint32_t(pack::ChunkKind::Emitters)) {
      EXPECT_EQ(e.flags & pack::kChunkRequired, 0u) << "optional";
    }
  }
}

TEST(SceneDescription, BadEmittersNameTheEmitterAndThePlace) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "obj.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(d / "emit.json", R"({"format": "meadow-scene", "version": 1, "groups": {"static": {"sources": ["obj.obj"]}},
    "emitters": [{"name": "Kettle", "kind": "steam", "position": [0, 1, 0]},
                 {"name": "Chimney", "kind": "smoke"},
                 {"name": "Pyre", "kind": "fire", "position": [0, 0, 0], "rate": 0},
                 {"name": "Torch", "kind": "fire", "position": [0, 0, 0], "size": "big"}]})");
  CookResult r = cook_dir(d / "emit.json", d / "out");
  EXPECT_EQ(r.status, CookResult::Status::BadInput);
  const std::string t = diags_text(r);
  EXPECT_NE(t.find("emit.json: error: at /emitters/0/kind: emitter 'Kettle': unsupported kind 'steam' (smoke or fire)"),
            std::string::npos) << t;
  EXPECT_NE(t.find("at /emitters/1: missing \"position\""), std::string::npos) << t;
  EXPECT_NE(t.find("at /emitters/2/rate:"), std::string::npos) << t;
  EXPECT_NE(t.find("at /emitters/3/size:"), std::string::npos) << t;

  write_text(d / "list.json", R"({"format": "meadow-scene", "version": 1, "groups": {"static": {"sources": ["obj.obj"]}},
    "emitters": {"kind": "smoke"}})");
  r = cook_dir(d / "list.json", d / "out");
  EXPECT_NE(diags_text(r).find("at /emitters: expected a list"), std::string::npos) << diags_text(r);

  std::string many;
  for (int i = 0; i < 17; ++i)
    many += std::string(i ? "," : "") + R"({"name": "E)" + std::to_string(i) + R"(", "kind": "smoke", "position": [0, 0, 0]})";
  write_text(d / "many.json", R"({"format": "meadow-scene", "version": 1, "groups": {"static": {"sources": ["obj.obj"]}},
    "emitters": [)" + many + "]}");
  r = cook_dir(d / "many.json", d / "out");
  EXPECT_EQ(r.status, CookResult::Status::BadInput);
  EXPECT_NE(diags_text(r).find("at /emitters: 17 emitters; a scene has at most 16"), std::string::npos) << diags_text(r);
}
