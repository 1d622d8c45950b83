// Dense forests thin out with distance (runtime/thinning.h), in the real viewer: a crowded stand
// seen from far away draws a few of its trees and still reads as the same stand; near, it is
// whole; with --thinning off every tree is drawn; the default scene keeps every tree. And what
// else decides which trees a view draws: a tree the wind leans into the view is not culled.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "default_scene.h"
#include "headless_util.h"
#include "meadow/pack/reader.h"
#include "runtime/runtime.h"
#include "runtime/thinning.h"

using namespace meadow;
using namespace meadow::test;

namespace {

// The small scene with its 60 trees crowded into a stand 1.5 m across at (-20, 0, -20).
const fs::path& crowded_stand() {
  static const fs::path packs = [] {
    const fs::path root = test_dir() / "thinning";
    const fs::path scene = write_small_scene(root / "src", 60);  // its scene.json
    nlohmann::json j;
    {
      std::ifstream in(scene);
      j = nlohmann::json::parse(in);
    }
    int i = 0;
    for (auto& t : j["groups"]["trees"]["instances"]) {
      const float a = 2.4f * float(i), r = 0.75f * std::sqrt(float(i++) / 60.0f);
      t["position"] = {-20.0f + r * std::cos(a), 0.0f, -20.0f + r * std::sin(a)};
    }
    std::ofstream(scene) << j.dump(1);
    const fs::path out = root / "packs";
    EXPECT_EQ(cook_dir(scene, out).status, meadow::cook::CookResult::Status::Ok);
    return out;
  }();
  return packs;
}

struct Seen {
  int instances = 0, thinned = 0;
  Image shot;
};

Seen look(const fs::path& packs, const std::string& camera, const std::string& extra, const std::string& name) {
  const fs::path shot = test_dir() / "thinning" / (name + ".png"), stats = test_dir() / "thinning" / (name + ".json");
  fs::remove(shot);
  fs::remove(stats);
  Ran r = meadow::test::view(packs.string() + " --headless --size 320x180 --camera " + camera + " --screenshot " + shot.string() +
               " --stats " + stats.string() + extra);
  EXPECT_EQ(r.rc, 0) << r.err;
  std::ifstream f(stats);
  const auto j = nlohmann::json::parse(f);
  return {j["instances_drawn"].get<int>(), j.value("thinned", -1), load_png(shot)};
}

}  // namespace

TEST(Thinning, ACrowdedStandFarAwayDrawsAFewTreesAndReadsTheSame) {
  // From 60 m off and low, the stand's crowns against the sky: far forms.
  const std::string far = "40,1,-20:-20,4,-20";
  const Seen thin = look(crowded_stand(), far, "", "far");
  const Seen whole = look(crowded_stand(), far, " --thinning off", "far_whole");
  ASSERT_TRUE(is_shot(thin.shot, 320, 180));
  ASSERT_TRUE(is_shot(whole.shot, 320, 180));
  EXPECT_EQ(whole.instances, 60);
  EXPECT_EQ(whole.thinned, 0);
  EXPECT_EQ(thin.thinned, 60 - thin.instances);
  // Every tree of the stand has the other 59 within its reach: a stand denser than any of the
  // default scene's (runtime/thinning.h), whose crowd keeps kThinKeepDense.
  EXPECT_EQ(thin.instances, int(meadow::view::kThinKeepDense)) << "a far crowd draws a few of its trees";
  // Above the horizon in the middle of the view (the house and the balloon are to the left),
  // what is not sky is the stand: as large either way, and where it is.
  const int x0 = thin.shot.w * 2 / 5, x1 = thin.shot.w * 3 / 5, y1 = thin.shot.h / 2 + 4;
  auto crowns = [&](const Image& img) {
    int n = 0;
    for (int y = 0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += img.at(x, y).b < 150;
    return n;
  };
  int apart = 0;  // pixels that are sky in one picture and crown in the other
  for (int y = 0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) apart += (thin.shot.at(x, y).b < 150) != (whole.shot.at(x, y).b < 150);
  const int a = crowns(thin.shot), b = crowns(whole.shot);
  EXPECT_GT(b, 150) << "the stand stands against the sky";
  EXPECT_NEAR(double(a), double(b), 0.05 * double(b)) << "crown pixels: thinned " << a << ", whole " << b;
  EXPECT_LT(apart, b / 10) << "the thinned stand covers the same sky";
}

TEST(Thinning, ACrowdedStandNearIsWhole) {
  const Seen near = look(crowded_stand(), "-20,6,-6:-20,4,-20", "", "near");  // 14 m off: whole trees
  EXPECT_EQ(near.thinned, 0);
  EXPECT_EQ(near.instances, 60);
}

TEST(Thinning, TheDefaultSceneKeepsEveryTreeAndItsCameraThinsNothing) {
  // Every tree of the default scene is rank 0, so no view of it, shadows included, leaves one out.
  auto r = pack::Pack::open(default_scene() / "trees.mpk");
  ASSERT_TRUE(r.ok()) << r.error().describe();
  const auto instances = r->table<pack::Instance>();
  ASSERT_GT(instances.size(), 1000u);
  const auto ranks = meadow::view::thinning_ranks(instances);
  EXPECT_EQ(std::count(ranks.begin(), ranks.end(), uint8_t(0)), std::ptrdiff_t(instances.size()));
  // And the viewer, from the scene's own camera, draws what it drew before.
  fs::create_directories(test_dir() / "thinning");
  const fs::path stats = test_dir() / "thinning" / "default.json";
  fs::remove(stats);
  Ran run = meadow::test::view(default_scene().string() + " --headless --size 320x180 --stats " + stats.string());
  ASSERT_EQ(run.rc, 0) << run.err;
  std::ifstream f(stats);
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j.value("thinned", -1), 0);
  EXPECT_GT(j["instances_drawn"].get<int>(), 100);
}

TEST(Thinning, ATreeTheWindCanLeanIntoTheViewIsNotCulled) {
  // The first oak of the small scene, and a camera looking along -z with the oak's box just
  // beyond the right edge of its view: outside it as cooked, inside it widened by half the sway
  // that --wind 2 can give the tree (runtime.h, sway_reach).
  auto opened = pack::Pack::open(cooked_scene() / "trees.mpk");
  ASSERT_TRUE(opened.ok()) << opened.error().describe();
  const auto instances = opened->table<pack::Instance>();
  const auto meshes = opened->table<pack::Mesh>();
  ASSERT_FALSE(instances.empty());
  const pack::Instance& oak = instances[0];
  ASSERT_NEAR(oak.transform[3], -30.0f, 0.01f);
  ASSERT_NEAR(oak.transform[11], 20.0f, 0.01f);
  const glm::vec3 lo = glm::make_vec3(oak.bounds.min), hi = glm::make_vec3(oak.bounds.max);
  const float reach = meadow::view::sway_reach(meshes[oak.mesh].bounds.max[1], oak.params[1] * 2.0f);
  ASSERT_GT(reach, 0.2f) << "the scene's wind sways its trees";
  const glm::mat4 proj = meadow::view::camera_projection(glm::radians(60.0f), 320.0f / 180.0f, 0.1f, 3000.0f);
  const float z = hi.z + 8.0f;
  auto sees = [&](float x, float widen) {
    const glm::mat4 view = glm::lookAt(glm::vec3(x, 4, z), glm::vec3(x, 4, z - 10), glm::vec3(0, 1, 0));
    const glm::vec3 w(widen, 0, widen);
    return meadow::view::Frustum::from(proj * view).intersects(lo - w, hi + w);
  };
  float out = lo.x - 40.0f, in = lo.x;  // the camera's x: the box half-widened unseen, seen
  ASSERT_FALSE(sees(out, 0.5f * reach));
  ASSERT_TRUE(sees(in, 0.5f * reach));
  for (int i = 0; i < 40; ++i) (sees(0.5f * (out + in), 0.5f * reach) ? in : out) = 0.5f * (out + in);
  ASSERT_FALSE(sees(in, 0.0f));
  ASSERT_TRUE(sees(in, reach));
  char camera[128];
  std::snprintf(camera, sizeof camera, "%.4f,4,%.4f:%.4f,4,%.4f", in, z, in, z - 10.0f);
  auto drawn = [&](const std::string& wind) {
    const fs::path stats = test_dir() / ("sway_" + wind + ".json");
    fs::remove(stats);
    Ran r = meadow::test::view(cooked_scene().string() + " --headless --frames 1 --size 320x180 --camera " + camera + " --time 0 --wind " + wind +
                 " --stats " + stats.string());
    EXPECT_EQ(r.rc, 0) << r.err;
    std::ifstream f(stats);
    return nlohmann::json::parse(f)["instances_drawn"].get<int>();
  };
  const int calm = drawn("0"), windy = drawn("2");
  EXPECT_GT(windy, calm) << "the oak the wind can lean into the view is drawn";
}
