// A lightning bolt (T): the strike's channel and branches (runtime/storm.h, bolt_shape), made on
// the CPU into camera-facing quads each frame it shows (kBoltSeconds), at least a few pixels
// wide at any distance, drawn added over the scene behind what stands in front of it. The
// flash it makes is the frame block's (mesh.frag, sky.glsl).
#pragma once

#include <glm/glm.hpp>
#include <string>

#include "passes/pass.h"
#include "runtime/storm.h"

namespace meadow::view {

class LightningPass {
 public:
  static constexpr float kCloudBase = 650.0f;  // m: where the bolt leaves the clouds

  bool init(std::string& error);
  // Draws `strike`'s bolt, `age` seconds old, seen from `eye`; the storm's centre is `centre`
  // (the renderer gives the camera's position: in the bolt's 0.15 s the camera moves a few
  // metres at most, against a strike's 250 m or more).
  void run(PassContext& c, const Strike& strike, float age, const glm::vec3& eye, const glm::vec3& centre,
           float pixel_angle);

 private:
  gl::Program program_;
  gl::VertexArray vao_;
  gl::Buffer vertices_;
  GLsizeiptr capacity_ = 0;
};

}  // namespace meadow::view
