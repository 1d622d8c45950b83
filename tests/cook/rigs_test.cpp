// Rigs (animated objects): every rig of a scene gets a mesh and a path of its own in the
// balloon pack, the path naming its mesh; an older scene's balloon group is one rig that sways.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "cook_fixture.h"

using namespace meadow;
using namespace meadow::test;
using cook::CookResult;
using nlohmann::json;

namespace {

// A boat: a box 3 m long at its rig's origin.
void write_boat(const fs::path& dir, const std::string& name, const char* material) {
  std::string obj = "mtllib " + name + ".mtl\no Hull\n";
  for (int i = 0; i < 8; ++i)
    obj += "v " + std::to_string(i & 1 ? 1.5 : -1.5) + " " + std::to_string(i & 2 ? 0.4 : -0.1) +
           " " + std::to_string(i & 4 ? 0.5 : -0.5) + "\n";
  obj += std::string("usemtl ") + material + "\n";
  for (const char* f : {"1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6"})
    obj += std::string("f ") + f + "\n";
  write_text(dir / (name + ".obj"), obj);
  write_text(dir / (name + ".mtl"), std::string("newmtl ") + material + "\nKd 0.5 0.3 0.2\n");
}

// Round a lake at water level: four samples a loop, turning.
json boat_rig(const std::string& name, float radius) {
  json samples = json::array();
  for (int k = 0; k < 4; ++k) {
    const float a = 1.5707963f * float(k);
    samples.push_back({{"position", {radius * std::cos(a), -0.55f, 17.0f + radius * std::sin(a)}},
                       {"rotation", {0.0f, std::sin(-0.5f * a), 0.0f, std::cos(-0.5f * a)}}});
  }
  return {{"name", name},
          {"sources", {name + ".obj"}},
          {"path", {{"sample_rate", 1}, {"loop", true}, {"samples", samples}}}};
}

class Rigs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_dir();
    fs::remove_all(dir_);
    scene_ = write_small_scene(dir_ / "src");
    out_ = dir_ / "out";
  }
  // The small scene with its groups changed by `edit`.
  void edit(const std::function<void(json& groups)>& change) {
    json doc = json::parse(std::ifstream(scene_));
    change(doc["groups"]);
    write_text(scene_, doc.dump(1));
  }
  fs::path dir_, scene_, out_;
};

TEST_F(Rigs, AnOlderScenesBalloonIsOneRigThatSways) {
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  pack::Pack p = open_pack(out_ / "balloon.mpk");
  const auto paths = p.table<pack::AnimationPath>();
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(p.string(paths[0].name), "balloon");
  EXPECT_EQ(paths[0].flags, pack::kPathLoops | pack::kPathSways);
  ASSERT_EQ(p.table<pack::Mesh>().size(), 1u);
  EXPECT_EQ(paths[0].mesh, 0u);
  EXPECT_EQ(paths[0].sample_count, 4u);
}

TEST_F(Rigs, EachRigGetsItsOwnMeshAndPath) {
  write_boat(dir_ / "src", "boat1", "Planks");
  write_boat(dir_ / "src", "boat2", "Planks");
  edit([](json& g) { g["rigs"] = {boat_rig("boat1", 5.0f), boat_rig("boat2", 3.0f)}; });
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  pack::Pack p = open_pack(out_ / "balloon.mpk");
  const auto paths = p.table<pack::AnimationPath>();
  const auto meshes = p.table<pack::Mesh>();
  ASSERT_EQ(paths.size(), 3u);  // the rigs, then the older balloon group
  ASSERT_EQ(meshes.size(), 3u);
  const char* names[] = {"boat1", "boat2", "balloon"};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(p.string(paths[i].name), names[i]);
    ASSERT_LT(paths[i].mesh, meshes.size());
    EXPECT_EQ(p.string(meshes[paths[i].mesh].name), names[i])
        << "path " << i << " moves its own rig's mesh";
    EXPECT_EQ(paths[i].sample_count, 4u);
    EXPECT_EQ(paths[i].first_sample, 4u * i);
  }
  EXPECT_EQ(paths[0].flags, pack::kPathLoops) << "a boat does not sway like a balloon";
  EXPECT_EQ(paths[2].flags, pack::kPathLoops | pack::kPathSways);
  // Each rig's mesh is modelled at its origin: the boats' boxes, not where their paths go.
  for (uint32_t m : {paths[0].mesh, paths[1].mesh}) {
    const pack::Batch& b = p.table<pack::Batch>()[meshes[m].first_batch];
    EXPECT_NEAR(b.bounds.min[0], -1.5f, 0.01f);
    EXPECT_NEAR(b.bounds.max[0], 1.5f, 0.01f);
  }
  const auto samples = p.table<pack::PathSample>();
  EXPECT_FLOAT_EQ(samples[4].position[0], 3.0f);  // boat2's first sample
  EXPECT_FLOAT_EQ(samples[4].position[1], -0.55f);
}

TEST_F(Rigs, ASceneWithoutRigsHasNoBalloonPack) {
  edit([](json& g) { g.erase("balloon"); });
  CookResult r = cook_dir(scene_, out_);
  ASSERT_EQ(r.status, CookResult::Status::Ok) << diags_text(r);
  EXPECT_FALSE(fs::exists(out_ / "balloon.mpk"));
  EXPECT_TRUE(fs::exists(out_ / "scene.mpk"));
}

TEST_F(Rigs, TwoRigsOfOneNameAreAnError) {
  write_boat(dir_ / "src", "boat1", "Planks");
  edit([](json& g) { g["rigs"] = {boat_rig("boat1", 5.0f), boat_rig("boat1", 3.0f)}; });
  CookResult r = cook_dir(scene_, out_);
  EXPECT_NE(r.status, CookResult::Status::Ok);
  EXPECT_NE(diags_text(r).find("at /groups/rigs/1/name: a second rig named 'boat1'"),
            std::string::npos)
      << diags_text(r);
}

TEST_F(Rigs, ARigNamedBalloonBesideABalloonGroupIsAnError) {
  write_boat(dir_ / "src", "balloon2", "Planks");
  edit([](json& g) {
    json rig = boat_rig("balloon2", 5.0f);
    rig["name"] = "balloon";
    g["rigs"] = {rig};
  });
  CookResult r = cook_dir(scene_, out_);
  EXPECT_NE(r.status, CookResult::Status::Ok);
  EXPECT_NE(diags_text(r).find("a rig is named 'balloon' too"), std::string::npos) << diags_text(r);
}

}  // namespace
