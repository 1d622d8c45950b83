# The pack format library: no GL, no assimp. Cooker, viewer, tools and tests link it.
find_package(meshoptimizer REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

add_library(meadow_pack STATIC
  src/names.cpp
  src/reader.cpp
  src/validate_chunks.cpp
  src/validate_tables.cpp
  src/summary.cpp
  src/texels.cpp
  src/writer.cpp)
target_include_directories(meadow_pack PUBLIC include)
target_link_libraries(meadow_pack
  PUBLIC meadow_version
  PRIVATE meshoptimizer::meshoptimizer PkgConfig::XXHASH meadow_warnings)
