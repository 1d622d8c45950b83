# The cooker library: importers, scene description, mesh and texture processing, the driver.
# No OpenGL. meadow-cook and the tests link it.
find_package(assimp REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# libsquish (BC1/BC3/BC4/BC5 block compression of textures). libnvtt-dev 2.0.8 was measured
# too: its quality modes crash in Debian's build, and its fastest mode is 1-3 dB below squish.
# Debian's libsquish.pc has an empty prefix (its include path reads "/include"), so the library
# is found directly.
find_path(SQUISH_INCLUDE_DIR squish.h REQUIRED)
find_library(SQUISH_LIBRARY squish REQUIRED)
add_library(meadow_squish INTERFACE)
target_include_directories(meadow_squish SYSTEM INTERFACE ${SQUISH_INCLUDE_DIR})
target_link_libraries(meadow_squish INTERFACE ${SQUISH_LIBRARY})

add_library(meadow_cook STATIC
  src/balloon_pack.cpp
  src/builder.cpp
  src/cache.cpp
  src/canonical_order.cpp
  src/cook.cpp
  src/diagnostics.cpp
  src/file_io.cpp
  src/geometry.cpp
  src/ground.cpp
  src/import.cpp
  src/import_gltf.cpp
  src/materials.cpp
  src/merged.cpp
  src/report.cpp
  src/scene.cpp
  src/scene_pack.cpp
  src/static_pack.cpp
  src/texture.cpp
  src/texture_cache.cpp
  src/tinygltf_impl.cpp
  src/tour.cpp
  src/trees_pack.cpp)
target_include_directories(meadow_cook PUBLIC include)
# tiny_gltf.h includes "json.hpp" and "stb_image.h" by their bare names.
target_include_directories(meadow_cook PRIVATE /usr/include/nlohmann /usr/include/stb)
# Third-party implementation code: not held to the project's warning flags.
set_source_files_properties(src/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")
target_link_libraries(meadow_cook
  PUBLIC meadow_pack glm::glm nlohmann_json::nlohmann_json
  PRIVATE meshoptimizer::meshoptimizer PkgConfig::STB meadow_squish meadow_warnings meadow_version ${CMAKE_DL_LIBS})

# The OBJ importer, the only user of assimp, as a module the cooker loads on its first OBJ
# (see src/obj_module.h): a cook that reads no OBJ never pays for loading assimp. It sits
# beside the programs in <build>/bin.
add_library(meadow_obj MODULE src/import_obj.cpp src/diagnostics.cpp)
target_include_directories(meadow_obj PRIVATE include $<TARGET_PROPERTY:meadow_pack,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(meadow_obj PRIVATE assimp::assimp glm::glm meadow_warnings meadow_version)
set_target_properties(meadow_obj PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin PREFIX "lib"
                                            OUTPUT_NAME meadow_obj)
target_compile_definitions(meadow_cook PRIVATE MEADOW_OBJ_MODULE_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(meadow_cook meadow_obj)
