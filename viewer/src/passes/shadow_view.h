// M: the shadow cascades' depth maps along the bottom of the frame, read as plain values.
#pragma once

#include <string>

#include "passes/pass.h"

namespace meadow::view {

class ShadowViewPass {
 public:
  bool init(std::string& error);
  // `maps`: the cascades' depth texture array; `values`: a sampler that reads depth as values
  // (no comparison).
  void run(PassContext& c, GLuint maps, GLuint values);

 private:
  gl::Program program_;
};

}  // namespace meadow::view
