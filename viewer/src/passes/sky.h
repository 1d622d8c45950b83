// The sky: a full-screen triangle at the far plane (depth 0, the cleared value), behind early
// fragment tests, so it is shaded only where nothing was drawn (sky.frag: the day and night
// cubemaps, the sun and the haze, from the frame block).
#pragma once

#include <string>

#include "passes/pass.h"

namespace meadow::view {

class SkyPass {
 public:
  bool init(std::string& error);
  void run(PassContext& c);

 private:
  gl::Program program_;
};

}  // namespace meadow::view
