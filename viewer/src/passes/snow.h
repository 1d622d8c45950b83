// Snow (K): one instanced draw of every flake (snow.vert places them around the camera, drifting
// and tumbling, gone where the sky occluder's roofs and ground stop them), tested against the
// scene's depth, blended over it, writing no depth. The cover it leaves is mesh.frag's.
#pragma once

#include <cstdint>
#include <string>

#include "passes/pass.h"

namespace meadow::view {

class SnowPass {
 public:
  bool init(std::string& error);
  void run(PassContext& c, uint32_t flakes);

 private:
  gl::Program program_;
};

}  // namespace meadow::view
