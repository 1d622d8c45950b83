// Rain (P) and snow (K): one instanced draw of every drop or flake, each placed by its vertex
// shader around the camera and stopped at the sky occluder's roofs and crowns (rain.vert,
// snow.vert), tested against the scene's depth, blended over it, writing no depth. One of these
// a weather, each with its own program.
#pragma once

#include <cstdint>
#include <string>

#include "passes/pass.h"

namespace meadow::view {

class PrecipitationPass {
 public:
  // `vertex` and `fragment`: the weather's shaders (shader_sources.h); `name` for errors.
  bool init(const char* vertex, const char* fragment, const char* name, std::string& error);
  // Draws `count` drops or flakes.
  void run(PassContext& c, uint32_t count);

 private:
  gl::Program program_;
};

}  // namespace meadow::view
