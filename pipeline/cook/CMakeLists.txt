# The cooker library: importers, scene description, mesh and texture processing, the driver.
# No OpenGL. meadow-cook and the tests link it.
find_package(assimp REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

add_library(meadow_cook STATIC
  src/cook.cpp
  src/diagnostics.cpp
  src/file_io.cpp
  src/heap.cpp
  src/geometry.cpp
  src/import_gltf.cpp
  src/import_obj.cpp
  src/scene.cpp
  src/texture.cpp
  src/tinygltf_impl.cpp)
target_include_directories(meadow_cook PUBLIC include)
# tiny_gltf.h includes "json.hpp" and "stb_image.h" by their bare names.
target_include_directories(meadow_cook PRIVATE /usr/include/nlohmann /usr/include/stb)
# Third-party implementation code: not held to the project's warning flags.
set_source_files_properties(src/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
target_link_libraries(meadow_cook
  PUBLIC meadow_pack glm::glm nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp meshoptimizer::meshoptimizer PkgConfig::STB meadow_warnings)
