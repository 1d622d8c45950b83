// H: the text overlay, lines of stb_easy_font text on a translucent panel at the top left,
// scaled with the frame (1x to 2x), drawn over everything.
#pragma once

#include <string>
#include <vector>

#include "passes/pass.h"

namespace meadow::view {

class OverlayPass {
 public:
  bool init(std::string& error);
  void run(PassContext& c, const std::vector<std::string>& lines);

 private:
  gl::Program program_;
  gl::Buffer vbo_;
  GLsizeiptr cap_ = 0;
  gl::VertexArray vao_;
};

}  // namespace meadow::view
