// Rain: one instanced draw of every drop (rain.vert places them around the camera, stops them at
// the sky occluder's roofs and crowns), tested against the scene's depth, blended over it,
// writing no depth.
#pragma once

#include <cstdint>
#include <string>

#include "passes/pass.h"

namespace meadow::view {

class RainPass {
 public:
  bool init(std::string& error);
  void run(PassContext& c, uint32_t drops);

 private:
  gl::Program program_;
};

}  // namespace meadow::view
