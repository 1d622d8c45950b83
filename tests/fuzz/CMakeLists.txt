# Fuzz targets, one function each (LLVMFuzzerTestOneInput in fuzz_TARGET.cpp):
#   pack_reader  the pack reader (untrusted packs)      obj_import   the OBJ importer (assimp)
#   gltf_import  the glTF/GLB importer (tinygltf)        scene_json   the scene.json parser
# With MEADOW_FUZZ (the `fuzz` preset: clang, libFuzzer, ASan + UBSan) each becomes a libFuzzer
# program, fuzz_TARGET, that scripts/fuzz.sh runs. In every test build each also becomes
# replay_TARGET, which runs the function on its seeds and on tests/fuzz/regressions/TARGET/
# (every crash fuzzing found, kept as a regression test): a ctest test per target.
set(_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_obj ${CMAKE_SOURCE_DIR}/pipeline/cook/src/import_obj.cpp ${CMAKE_SOURCE_DIR}/pipeline/cook/src/diagnostics.cpp)
set(_models /usr/share/assimp/models)

set(seeds_pack_reader ${CMAKE_SOURCE_DIR}/tests/fixtures/sample_v5.mpk)
set(seeds_obj_import ${CMAKE_SOURCE_DIR}/assets_src/countryside/trees.obj ${CMAKE_SOURCE_DIR}/assets_src/countryside/balloon.obj
    ${_models}/OBJ/box.obj ${_models}/OBJ/cube_usemtl.obj ${_models}/OBJ/number_formats.obj)
set(seeds_gltf_import ${_models}/glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf
    ${_models}/glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb ${_models}/glTF2/cameras/Cameras.gltf)
set(seeds_scene_json ${CMAKE_SOURCE_DIR}/assets_src/countryside/scene.json)

find_package(assimp REQUIRED)
find_package(glm REQUIRED)

function(meadow_fuzz_target name kind)
  set(exe ${kind}_${name})
  if(kind STREQUAL "fuzz")
    add_executable(${exe} ${_fuzz_dir}/fuzz_${name}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${exe} ${_fuzz_dir}/fuzz_${name}.cpp ${_fuzz_dir}/replay_main.cpp)
  endif()
  if(name STREQUAL "pack_reader")
    target_link_libraries(${exe} PRIVATE meadow_pack)
  elseif(name STREQUAL "obj_import")
    target_sources(${exe} PRIVATE ${_obj})
    target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/pipeline/cook/include)
    target_link_libraries(${exe} PRIVATE meadow_pack assimp::assimp glm::glm meadow_version)
  else()
    target_link_libraries(${exe} PRIVATE meadow_cook)
  endif()
endfunction()

set(MEADOW_FUZZ_TARGETS pack_reader obj_import gltf_import scene_json CACHE INTERNAL "")
foreach(t IN LISTS MEADOW_FUZZ_TARGETS)
  if(MEADOW_FUZZ)
    meadow_fuzz_target(${t} fuzz)
  endif()
  if(MEADOW_BUILD_TESTS)
    meadow_fuzz_target(${t} replay)
    set(_inputs)
    foreach(s IN LISTS seeds_${t})
      if(EXISTS ${s})
        list(APPEND _inputs ${s})
      endif()
    endforeach()
    if(EXISTS ${_fuzz_dir}/regressions/${t})
      list(APPEND _inputs ${_fuzz_dir}/regressions/${t})
    endif()
    add_test(NAME fuzz_replay.${t} COMMAND replay_${t} ${_inputs})
    set_tests_properties(fuzz_replay.${t} PROPERTIES LABELS quick)
    if(t STREQUAL "obj_import")
      # assimp leaks the meshes of OBJs it refuses (see scripts/fuzz.sh); ASan still checks the rest.
      set_tests_properties(fuzz_replay.${t} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
    endif()
  endif()
  # For scripts/fuzz.sh: the seeds, one per line.
  string(REPLACE ";" "\n" _lines "${seeds_${t}}")
  file(WRITE ${CMAKE_BINARY_DIR}/fuzz_seeds_${t}.txt "${_lines}\n")
endforeach()
