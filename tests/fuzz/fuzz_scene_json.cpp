// libFuzzer target: the scene description parser (scene.json) on untrusted text.
#include "fuzz_input_file.h"
#include "meadow/cook/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  meadow::cook::SceneDesc scene;
  meadow::cook::Diagnostics diags;
  (void)meadow::cook::parse_scene(meadow::fuzz::input_file(data, size, "scene.json"), scene, diags);
  return 0;
}
