cmake_minimum_required(VERSION 3.25)
project(meadow VERSION 0.1.0 DESCRIPTION "Countryside asset pipeline and scene viewer"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every program lands in <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(MEADOW_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MEADOW_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(MEADOW_BUILD_VIEWER "Build meadow-view (the fuzz preset builds the pipeline alone)" ON)
option(MEADOW_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

add_library(meadow_warnings INTERFACE)
target_compile_options(meadow_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${MEADOW_WARNINGS_AS_ERRORS}>:-Werror>)

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/meadow/version.h @ONLY)
add_library(meadow_version INTERFACE)
target_include_directories(meadow_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

add_subdirectory(pipeline)
if(MEADOW_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()

if(MEADOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(MEADOW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# `assets`: cook the default scene with real dependencies, one build step per pack
# (`meadow-cook --only`), so Ninja cooks the packs side by side and re-runs a step only when
# a file it read changed (each step's depfile lists them). The scene pack's step comes last:
# it records the other packs' content hashes. Which packs there are is read from scene.json
# when CMake configures, and CMake configures again when scene.json changes.
set(MEADOW_ASSETS_SOURCE "${CMAKE_SOURCE_DIR}/assets_src/countryside" CACHE PATH "Scene folder to cook")
set(MEADOW_ASSETS_OUTPUT "${CMAKE_SOURCE_DIR}/build_assets/countryside" CACHE PATH "Where the packs go")
if(EXISTS "${MEADOW_ASSETS_SOURCE}/scene.json")
  file(READ "${MEADOW_ASSETS_SOURCE}/scene.json" _scene_text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${MEADOW_ASSETS_SOURCE}/scene.json")
  set(_packs static)
  foreach(_group trees balloon rigs)
    string(JSON _value ERROR_VARIABLE _missing GET "${_scene_text}" groups ${_group})
    if(NOT _missing)
      if(_group STREQUAL "rigs")
        set(_group balloon)  # balloon.mpk holds every rig, and an older scene's balloon
      endif()
      list(APPEND _packs ${_group})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES _packs)
  set(_pack_stamps)
  foreach(_pack IN LISTS _packs ITEMS scene)
    set(_stamp "${CMAKE_BINARY_DIR}/assets_${_pack}.stamp")
    set(_after)
    if(_pack STREQUAL "scene")
      set(_after ${_pack_stamps})
    endif()
    add_custom_command(
      OUTPUT "${_stamp}"
      COMMAND meadow-cook "${MEADOW_ASSETS_SOURCE}/scene.json" -o "${MEADOW_ASSETS_OUTPUT}" --only ${_pack} -q
              --depfile "${CMAKE_BINARY_DIR}/assets_${_pack}.d" --stamp "${_stamp}"
      DEPENDS meadow-cook "${MEADOW_ASSETS_SOURCE}/scene.json" ${_after}
      DEPFILE "${CMAKE_BINARY_DIR}/assets_${_pack}.d"
      COMMENT "Cooking ${_pack}.mpk"
      VERBATIM)
    list(APPEND _pack_stamps "${_stamp}")
  endforeach()
  add_custom_target(assets DEPENDS ${_pack_stamps})
else()
  add_custom_target(assets
    COMMAND ${CMAKE_COMMAND} -E echo "${MEADOW_ASSETS_SOURCE}/scene.json does not exist: nothing to cook"
    VERBATIM)
endif()
