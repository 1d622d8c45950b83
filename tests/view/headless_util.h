// Helpers of the headless viewer tests: run the real viewer, read its PNGs, the small scene
// cooked once per test process.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "../cook/cook_fixture.h"

namespace meadow::test {

struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> px;
  glm::ivec3 at(int x, int y) const {
    const uint8_t* p = &px[(size_t(y) * w + x) * 4];
    return {p[0], p[1], p[2]};
  }
  // Mean colour of a rectangle given in fractions of the image.
  glm::vec3 mean(float x0, float y0, float x1, float y1) const;
};

Image load_png(const fs::path& p);
double mean_abs_diff(const Image& a, const Image& b);

struct Ran {
  int rc;
  std::string out, err;
};
// Runs meadow-view with `args`, capturing its output.
Ran view(const std::string& args);

// The small scene (24 trees and the shelter), cooked into the running test's own folder
// (ctest runs tests in parallel processes, so nothing is shared between them).
const fs::path& cooked_scene();

inline const char* kSize = " --size 320x180 ";
// From the grassy corner of the terrain towards the house, the trees and the dirt beyond.
inline const char* kCamera = " --camera 30,6,-30:0,1,0 ";

// The small scene from kCamera, two frames, after pressing `press`, written to `png`; `extra`
// adds options.
Image shot_after(const std::string& press, const fs::path& png, const std::string& extra = "");

}  // namespace meadow::test
