// The OBJ importer is a module of its own, libmeadow_obj.so, because it is the one part of the
// cooker that needs assimp, and assimp is expensive to load: its 42 000 relocations are most of
// a cooker start (6 ms of 11 on the 2-core build machine), paid by every run, even a re-cook
// that imports nothing or a glTF cook. The cooker loads the module the first time it imports
// an OBJ (import.cpp). Both sides are built from the same tree; obj_module_build() is the
// identity both compile in, so a module from another build is refused, not trusted.
#pragma once

#include <filesystem>
#include <string>

#include "meadow/cook/source.h"
#include "meadow/version.h"

namespace meadow::cook {

// In the module: the importer itself (import_obj.cpp).
bool import_obj_with_assimp(const std::filesystem::path& path, SourceModel& out, Diagnostics& diags);

// The version, and the layout of every type that crosses between the two.
inline const char* obj_module_build() {
  static const std::string id = std::string(MEADOW_VERSION) + " layout " + std::to_string(sizeof(SourceModel)) + "." +
                                std::to_string(sizeof(SourceMesh)) + "." + std::to_string(sizeof(SourceMaterial)) + "." +
                                std::to_string(sizeof(SourceNode)) + "." + std::to_string(sizeof(TextureRef)) + "." +
                                std::to_string(sizeof(Diagnostics)) + "." + std::to_string(sizeof(std::string)) + "." +
                                std::to_string(sizeof(std::filesystem::path));
  return id.c_str();
}

// The module's exports, found with dlsym.
using ObjBuildFn = const char* (*)();
using ObjImportFn = bool (*)(const std::filesystem::path*, SourceModel*, Diagnostics*);
inline constexpr const char* kObjModuleFile = "libmeadow_obj.so";

}  // namespace meadow::cook
