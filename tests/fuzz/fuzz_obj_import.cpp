// libFuzzer target: the OBJ importer (assimp, as the cooker's OBJ module runs it) on untrusted
// text, then the cooker's own checks of what it hands over.
#include "../../pipeline/cook/src/obj_module.h"
#include "fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  meadow::cook::SourceModel model;
  meadow::cook::Diagnostics diags;
  (void)meadow::cook::import_obj_with_assimp(meadow::fuzz::input_file(data, size, "model.obj"), model, diags);
  return 0;
}
