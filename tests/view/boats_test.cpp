// The default scene's boats: rigs of the balloon pack that circle the lake on the water, posed
// as the viewer poses them each frame (rig_transforms), over their whole loop.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "default_scene.h"
#include "meadow/pack/reader.h"
#include "runtime/runtime.h"

using namespace meadow;
using namespace meadow::test;

namespace {

constexpr float kWater = -0.55f;                 // the lake's surface (author_countryside.py)
constexpr float kLakeX = -2.0f, kLakeZ = 17.0f;  // its centre
constexpr float kLakeRadius = 8.0f;              // its shore (the water reaches 1.5 m beyond)

TEST(Boats, CircleTheLakeOnItsWaterFacingTheWayTheyGo) {
  auto r = pack::Pack::open(default_scene() / "balloon.mpk");
  ASSERT_TRUE(r.ok()) << r.error().describe();
  const pack::Pack& p = *r;
  std::vector<uint32_t> boats;
  for (const pack::AnimationPath& path : p.table<pack::AnimationPath>())
    if (!(path.flags & pack::kPathSways)) boats.push_back(path.mesh);
  ASSERT_EQ(boats.size(), 2u) << "the default scene has two boats beside its balloon";
  for (uint32_t mesh : boats) {
    ASSERT_LT(mesh, p.table<pack::Mesh>().size());
    float travelled = 0, lowest = 1e9f, highest = -1e9f;
    for (float t = 0; t < 48.0f; t += 0.5f) {
      const glm::mat4 now = view::rig_transforms(p, t)[mesh],
                      next = view::rig_transforms(p, t + 0.5f)[mesh];
      const glm::vec3 at(now[3]), step = glm::vec3(next[3]) - at;
      lowest = std::min(lowest, at.y);
      highest = std::max(highest, at.y);
      EXPECT_LT(std::hypot(at.x - kLakeX, at.z - kLakeZ), kLakeRadius - 1.5f)
          << "t " << t << ": on the lake, clear of its shore";
      travelled += glm::length(step);
      // The bow (+x, as modelled) leads; the boat sits level within a few degrees.
      const glm::vec3 bow = glm::normalize(glm::vec3(now[0])),
                      up = glm::normalize(glm::vec3(now[1]));
      EXPECT_GT(glm::dot(bow, glm::normalize(step)), 0.95f) << "t " << t;
      EXPECT_GT(up.y, std::cos(glm::radians(5.0f))) << "t " << t;
    }
    EXPECT_GT(lowest, kWater - 0.06f) << "it bobs on the water, a few centimetres";
    EXPECT_LT(highest, kWater + 0.06f);
    EXPECT_GT(highest - lowest, 0.02f) << "it bobs";
    EXPECT_GT(travelled, 15.0f) << "once round the lake in the loop";
  }
  // The balloon, beside them, still flies (and sways).
  for (const pack::AnimationPath& path : p.table<pack::AnimationPath>())
    if (path.flags & pack::kPathSways) {
      ASSERT_LT(path.mesh, p.table<pack::Mesh>().size());
      EXPECT_GT(view::rig_transforms(p, 3.0f)[path.mesh][3].y, 15.0f);
    }
}

}  // namespace
