#include <gtest/gtest.h>

#include "cook_fixture.h"
#include "meadow/cook/source.h"

using namespace meadow;
using namespace meadow::test;
using cook::Diagnostic;

namespace {

struct Imported {
  bool ok;
  cook::SourceModel model;
  cook::Diagnostics diags;
  std::string text() const {
    std::string s;
    for (const auto& d : diags.items()) s += d.format() + "\n";
    return s;
  }
};

Imported import(const fs::path& p) {
  Imported r;
  r.ok = cook::import_model(p, r.model, r.diags);
  return r;
}

}  // namespace

TEST(ObjImport, ReadsNegativeIndicesAndMaterials) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "a.mtl", "newmtl Red\nKd 0.8 0.1 0.1\nd 1\nNs 40\n");
  write_text(d / "a.obj",
             "mtllib a.mtl\no Tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl Red\nf -4 -3 -2\nf 2 4 3\n");
  Imported r = import(d / "a.obj");
  ASSERT_TRUE(r.ok) << r.text();
  ASSERT_EQ(r.model.meshes.size(), 1u);
  EXPECT_EQ(r.model.meshes[0].indices.size(), 6u);
  ASSERT_LT(r.model.meshes[0].material, r.model.materials.size());
  const auto& m = r.model.materials[r.model.meshes[0].material];
  EXPECT_EQ(m.name, "Red");
  EXPECT_FLOAT_EQ(m.base_color.r, 0.8f);
  EXPECT_FLOAT_EQ(m.shininess, 40.0f);
  EXPECT_EQ(m.alpha_mode, pack::AlphaMode::Opaque);
}

TEST(ObjImport, AnOutOfRangeFaceIndexIsAnErrorWithItsLine) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  Imported r = import(d / "bad.obj");
  EXPECT_FALSE(r.ok);
  ASSERT_TRUE(r.diags.has_errors());
  const Diagnostic& e = r.diags.items()[0];
  EXPECT_EQ(e.line, 5);
  EXPECT_EQ(e.format().rfind((d / "bad.obj").string() + ":5: error: face refers to vertex 9", 0), 0u) << e.format();
}

TEST(ObjImport, AZeroOrTooNegativeIndexIsAnError) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\nf -4 1 2\n");
  Imported r = import(d / "z.obj");
  EXPECT_FALSE(r.ok);
  ASSERT_GE(r.diags.items().size(), 2u) << r.text();
  EXPECT_EQ(r.diags.items()[0].line, 4);
  EXPECT_EQ(r.diags.items()[1].line, 5);
}

TEST(ObjImport, AMissingMtlIsAWarningWithAFlatFallback) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "m.obj", "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Stone\nf 1 2 3\n");
  Imported r = import(d / "m.obj");
  ASSERT_TRUE(r.ok) << r.text();
  ASSERT_EQ(r.diags.items().size(), 1u) << r.text();
  EXPECT_EQ(r.diags.items()[0].severity, Diagnostic::Severity::Warning);
  EXPECT_EQ(r.diags.items()[0].line, 1);
  EXPECT_NE(r.diags.items()[0].message.find("nowhere.mtl"), std::string::npos);
  ASSERT_EQ(r.model.meshes.size(), 1u);
  ASSERT_LT(r.model.meshes[0].material, r.model.materials.size());
  EXPECT_FALSE(r.model.materials[r.model.meshes[0].material].base_color_texture);
}

TEST(ObjImport, AMissingTextureIsAWarningNamingTheMtlLine) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "t.mtl", "# comment\nnewmtl Wood\nKd 1 1 1\nmap_Kd planks.png\n");
  write_text(d / "t.obj", "mtllib t.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Wood\nf 1 2 3\n");
  Imported r = import(d / "t.obj");
  ASSERT_TRUE(r.ok) << r.text();
  ASSERT_EQ(r.diags.items().size(), 1u) << r.text();
  EXPECT_EQ(r.diags.items()[0].format().rfind((d / "t.mtl").string() + ":4: warning: texture 'planks.png' not found", 0), 0u)
      << r.text();
  ASSERT_EQ(r.model.meshes.size(), 1u);
  ASSERT_LT(r.model.meshes[0].material, r.model.materials.size());
  EXPECT_TRUE(r.model.materials[r.model.meshes[0].material].base_color_texture.missing);
}

TEST(ObjImport, TexturePathsWithBackslashesSpacesAndOptionsResolve) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_png(d / "tex dir/my bark.png", 4, 4, [](int, int) { return 0xFF808080u; });
  write_png(d / "mask.png", 4, 4, [](int x, int) { return x < 2 ? 0xFFFFFFFFu : 0xFF000000u; });
  write_text(d / "p.mtl",
             "newmtl Bark\nmap_Kd -s 2 2 1 -o 0.5 0.5 tex dir\\my bark.png\nmap_d /elsewhere/machine/mask.png\n");
  write_text(d / "p.obj", "mtllib p.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Bark\nf 1 2 3\n");
  Imported r = import(d / "p.obj");
  ASSERT_TRUE(r.ok) << r.text();
  EXPECT_TRUE(r.diags.items().empty()) << r.text();
  ASSERT_EQ(r.model.meshes.size(), 1u);
  ASSERT_LT(r.model.meshes[0].material, r.model.materials.size());
  const auto& m = r.model.materials[r.model.meshes[0].material];
  EXPECT_EQ(m.base_color_texture.path, (d / "tex dir/my bark.png").lexically_normal());
  EXPECT_EQ(m.alpha_texture.path, (d / "mask.png").lexically_normal());  // found beside the MTL
  EXPECT_EQ(m.alpha_mode, pack::AlphaMode::Cutout);
}

TEST(ObjImport, TransparencyFromDAndTr) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "g.mtl", "newmtl Glass\nKd 1 1 1\nTr 0.75\n");
  write_text(d / "g.obj", "mtllib g.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Glass\nf 1 2 3\n");
  Imported r = import(d / "g.obj");
  ASSERT_TRUE(r.ok) << r.text();
  ASSERT_EQ(r.model.meshes.size(), 1u);
  ASSERT_LT(r.model.meshes[0].material, r.model.materials.size());
  const auto& m = r.model.materials[r.model.meshes[0].material];
  EXPECT_FLOAT_EQ(m.base_color.a, 0.25f);
  EXPECT_EQ(m.alpha_mode, pack::AlphaMode::Blend);
  EXPECT_EQ(r.model.materials.size(), 1u) << "only materials that meshes use";
}

TEST(GltfImport, AMeshSharedByNodesIsPlacedByEachAndFactorsAreRead) {
  fs::path d = test_dir();
  fs::remove_all(d);
  // One triangle (positions only), placed by two nodes; a MASK material.
  fs::create_directories(d);
  const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::string bin(reinterpret_cast<const char*>(pos), sizeof pos);
  std::ofstream(d / "tri.bin", std::ios::binary) << bin;
  write_text(d / "tri.gltf", R"({
    "asset": {"version": "2.0"},
    "buffers": [{"uri": "tri.bin", "byteLength": 36}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0,0,0], "max": [1,1,0]}],
    "materials": [{"name": "Leaf", "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.6, 0.1, 1]},
                   "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": true}],
    "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
    "nodes": [{"mesh": 0, "translation": [5, 0, 0]}, {"mesh": 0, "translation": [-5, 0, 0], "extras": {"group": "trees"}}],
    "scenes": [{"nodes": [0, 1]}], "scene": 0
  })");
  Imported r = import(d / "tri.gltf");
  ASSERT_TRUE(r.ok) << r.text();
  ASSERT_EQ(r.model.meshes.size(), 1u);
  ASSERT_EQ(r.model.nodes.size(), 2u);
  EXPECT_FLOAT_EQ(r.model.nodes[0].transform[3][0], 5.0f);
  EXPECT_FLOAT_EQ(r.model.nodes[1].transform[3][0], -5.0f);
  EXPECT_NE(r.model.nodes[1].extras.find("trees"), std::string::npos);
  ASSERT_EQ(r.model.materials.size(), 1u);
  EXPECT_EQ(r.model.meshes[0].material, 0u);
  const auto& m = r.model.materials[0];
  EXPECT_EQ(m.alpha_mode, pack::AlphaMode::Cutout);
  EXPECT_FLOAT_EQ(m.alpha_cutoff, 0.3f);
  EXPECT_FLOAT_EQ(m.base_color.g, 0.6f);
  EXPECT_TRUE(m.double_sided);
}

TEST(GltfImport, AnAccessorPastItsBufferIsAnError) {
  fs::path d = test_dir();
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "short.bin", std::ios::binary) << std::string(24, '\0');
  write_text(d / "short.gltf", R"({
    "asset": {"version": "2.0"},
    "buffers": [{"uri": "short.bin", "byteLength": 24}],
    "bufferViews": [{"buffer": 0, "byteLength": 24}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]
  })");
  Imported r = import(d / "short.gltf");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.text().find("runs past the end"), std::string::npos) << r.text();
}

TEST(ModelImport, AnUnknownExtensionIsAnError) {
  fs::path d = test_dir();
  fs::remove_all(d);
  write_text(d / "x.fbx", "nope");
  Imported r = import(d / "x.fbx");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.text().find("unknown model format"), std::string::npos);
}

// Sidedness: OBJ has none, and Blender draws both sides; open surfaces are drawn so.
namespace {
cook::SourceMesh mesh_of(std::vector<glm::vec3> positions, std::vector<uint32_t> indices) {
  cook::SourceMesh m;
  m.positions = std::move(positions);
  m.indices = std::move(indices);
  return m;
}

// A tetrahedron, each triangle with its own three corners (as an importer may give them).
cook::SourceMesh split_tetrahedron() {
  const glm::vec3 p[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  cook::SourceMesh m;
  for (const auto& f : faces)
    for (int k : f) {
      m.indices.push_back(uint32_t(m.positions.size()));
      m.positions.push_back(p[k]);
    }
  return m;
}
}  // namespace

TEST(Sidedness, AClosedMeshIsNotOpenWhateverItsCornersAndASheetIs) {
  EXPECT_FALSE(cook::is_open_surface(split_tetrahedron()));
  // The same tetrahedron with one corner at -0 instead of 0: still the same position.
  cook::SourceMesh signed_zero = split_tetrahedron();
  signed_zero.positions[0].x = -0.0f;
  EXPECT_FALSE(cook::is_open_surface(signed_zero));
  // Take a face away: open.
  cook::SourceMesh three = split_tetrahedron();
  three.indices.resize(9);
  EXPECT_TRUE(cook::is_open_surface(three));
  // A roof's sheet: two triangles, four edges of one triangle each.
  EXPECT_TRUE(cook::is_open_surface(mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {0, 1, 2, 0, 2, 3})));
  EXPECT_FALSE(cook::is_open_surface(mesh_of({}, {})));
}

TEST(Sidedness, AMaterialAnOpenSurfaceUsesIsDrawnDoubleSided) {
  cook::SourceModel model;
  model.materials.resize(3);
  model.materials[2].double_sided = true;  // said so by its source: not inferred
  model.meshes.push_back(split_tetrahedron());  // material 0: closed
  model.meshes.push_back(mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {0, 1, 2}));
  model.meshes.back().material = 1;
  model.meshes.push_back(mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {0, 1, 2}));
  model.meshes.back().material = 2;
  cook::double_side_open_surfaces(model);
  EXPECT_FALSE(model.materials[0].double_sided);
  EXPECT_TRUE(model.materials[1].double_sided);
  EXPECT_TRUE(model.materials[1].double_sided_inferred);
  EXPECT_TRUE(model.materials[2].double_sided);
  EXPECT_FALSE(model.materials[2].double_sided_inferred);
}

TEST(Sidedness, AClosedObjectSplitByMaterialIsClosedAndItsOpenPartIsFound) {
  // The tetrahedron's four faces as two parts (two materials of one object): closed together,
  // each half open alone.
  const cook::SourceMesh whole = split_tetrahedron();
  cook::SourceMesh a = whole, b = whole;
  a.indices.assign(whole.indices.begin(), whole.indices.begin() + 6);
  b.indices.assign(whole.indices.begin() + 6, whole.indices.end());
  b.material = 1;
  const cook::SourceMesh* parts[] = {&a, &b};
  EXPECT_EQ(cook::open_parts(parts), std::vector<bool>({false, false}));
  EXPECT_TRUE(cook::is_open_surface(a));
  // Through the model: one object ("Box", a node per part) keeps both materials culled; the same
  // two parts as separate objects are each open.
  cook::SourceModel model;
  model.materials.resize(2);
  model.meshes = {a, b};
  model.nodes.resize(2);
  model.nodes[0].name = model.nodes[1].name = "Box";
  model.nodes[1].mesh = 1;
  cook::double_side_open_surfaces(model);
  EXPECT_FALSE(model.materials[0].double_sided);
  EXPECT_FALSE(model.materials[1].double_sided);
  model.nodes[1].name = "Other";
  cook::double_side_open_surfaces(model);
  EXPECT_TRUE(model.materials[0].double_sided);
  EXPECT_TRUE(model.materials[1].double_sided);
  // A sheet beside a closed part of the same object: only the sheet's material.
  cook::SourceModel mixed;
  mixed.materials.resize(2);
  mixed.meshes = {whole, mesh_of({{5, 0, 0}, {6, 0, 0}, {6, 1, 0}}, {0, 1, 2})};
  mixed.meshes[1].material = 1;
  mixed.nodes.resize(2);
  mixed.nodes[0].name = mixed.nodes[1].name = "Shed";
  mixed.nodes[1].mesh = 1;
  cook::double_side_open_surfaces(mixed);
  EXPECT_FALSE(mixed.materials[0].double_sided);
  EXPECT_TRUE(mixed.materials[1].double_sided);
}
