// libFuzzer target: the glTF importer (tinygltf and the cooker's checks of accessors, buffers
// and nodes) on untrusted bytes, as a .glb when they start with the binary magic, else .gltf.
#include <cstring>

#include "fuzz_input_file.h"
#include "meadow/cook/source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  meadow::cook::SourceModel model;
  meadow::cook::Diagnostics diags;
  (void)meadow::cook::import_gltf(meadow::fuzz::input_file(data, size, glb ? "model.glb" : "model.gltf"), model, diags);
  return 0;
}
