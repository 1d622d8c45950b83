find_package(GTest REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

# Pack format: fast, the inner loop (`ctest -L quick`).
add_executable(pack_tests
  pack/sample_pack.cpp
  pack/golden_test.cpp
  pack/reader_test.cpp
  pack/writer_test.cpp
  pack/tool_test.cpp
  pack/texels_test.cpp)
target_link_libraries(pack_tests PRIVATE meadow_pack GTest::gtest_main
                      nlohmann_json::nlohmann_json meadow_warnings)
target_compile_definitions(pack_tests PRIVATE
  MEADOW_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  MEADOW_PACK_EXE="$<TARGET_FILE:meadow-pack>")
add_dependencies(pack_tests meadow-pack)
gtest_discover_tests(pack_tests PROPERTIES LABELS quick DISCOVERY_TIMEOUT 30)

# The cooker.
add_executable(cook_tests
  cook/cook_fixture.cpp
  cook/import_test.cpp
  cook/cook_test.cpp
  cook/crash_test.cpp
  cook/cli_test.cpp
  cook/ground_test.cpp
  cook/rigs_test.cpp)
target_link_libraries(cook_tests PRIVATE meadow_cook meadow_squish GTest::gtest_main nlohmann_json::nlohmann_json meadow_warnings)
target_include_directories(cook_tests PRIVATE /usr/include/stb)
target_link_libraries(cook_tests PRIVATE stb)
target_compile_definitions(cook_tests PRIVATE
  MEADOW_COOK_EXE="$<TARGET_FILE:meadow-cook>"
  MEADOW_PACK_EXE="$<TARGET_FILE:meadow-pack>"
  MEADOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(cook_tests meadow-cook meadow-pack)
gtest_discover_tests(cook_tests TEST_FILTER "-AssimpTestModels.*" PROPERTIES LABELS quick DISCOVERY_TIMEOUT 30)
gtest_discover_tests(cook_tests TEST_FILTER "AssimpTestModels.*" TEST_SUFFIX ".corpus"
                     PROPERTIES LABELS corpus TIMEOUT 1800 DISCOVERY_TIMEOUT 30)

# Bad input end to end (#12): the real meadow-cook, meadow-pack and meadow-view on broken
# inputs, one case a test; the viewer's cases run headless on llvmpipe.
add_executable(bad_input_tests cook/bad_input_test.cpp cook/cook_fixture.cpp)
target_link_libraries(bad_input_tests PRIVATE meadow_cook GTest::gtest_main stb meadow_warnings)
target_include_directories(bad_input_tests PRIVATE /usr/include/stb)
target_compile_definitions(bad_input_tests PRIVATE
  MEADOW_COOK_EXE="$<TARGET_FILE:meadow-cook>"
  MEADOW_PACK_EXE="$<TARGET_FILE:meadow-pack>"
  MEADOW_VIEW_EXE="$<TARGET_FILE:meadow-view>")
add_dependencies(bad_input_tests meadow-cook meadow-pack meadow-view)
gtest_discover_tests(bad_input_tests TEST_FILTER "-*BadInputView.*" PROPERTIES LABELS quick DISCOVERY_TIMEOUT 30)
gtest_discover_tests(bad_input_tests TEST_FILTER "*BadInputView.*" PROPERTIES LABELS headless TIMEOUT 300
                     DISCOVERY_TIMEOUT 30)

# Benchmarks: built with the tests, run by scripts/bench.sh (figures, not pass/fail).
add_executable(cook_bench bench/cook_bench.cpp)
# The load benchmark's baseline: the original program's start-up (assimp, stb_image, glTexImage2D).
find_package(assimp REQUIRED)
add_executable(source_load bench/source_load.cpp)
target_link_libraries(source_load PRIVATE meadow_viewer assimp::assimp meadow_warnings)
target_include_directories(source_load PRIVATE /usr/include/stb)
target_link_libraries(source_load PRIVATE stb)
target_link_libraries(cook_bench PRIVATE meadow_cook meshoptimizer::meshoptimizer meadow_warnings)
target_include_directories(cook_bench PRIVATE /usr/include/nlohmann /usr/include/stb)

# The viewer's runtime scene, without GL (quick).
add_executable(view_runtime_tests view/runtime_test.cpp view/reflectors_test.cpp view/lamp_shadows_test.cpp view/pipeline_desc_test.cpp view/frame_state_test.cpp
               view/cascades_test.cpp view/camera_limits_test.cpp view/canopy_test.cpp view/panel_test.cpp
               view/thinning_test.cpp view/alpha_mask_test.cpp)
target_link_libraries(view_runtime_tests PRIVATE meadow_runtime GTest::gtest_main meadow_warnings)
gtest_discover_tests(view_runtime_tests PROPERTIES LABELS quick DISCOVERY_TIMEOUT 30)

# The programs' command lines and their heap (quick).
add_executable(cli_tests cli/args_test.cpp cli/heap_test.cpp)
target_link_libraries(cli_tests PRIVATE meadow_cli meadow_viewer GTest::gtest_main meadow_warnings)
gtest_discover_tests(cli_tests PROPERTIES LABELS quick DISCOVERY_TIMEOUT 30)

add_executable(view_loader_tests view/loader_test.cpp pack/sample_pack.cpp)
target_link_libraries(view_loader_tests PRIVATE meadow_viewer GTest::gtest_main meadow_warnings)
gtest_discover_tests(view_loader_tests PROPERTIES LABELS quick DISCOVERY_TIMEOUT 30)

# The frame loop's parts that need no GL: the --stats figures and JSON, the command line's
# script (--press, --hold, --views, the time step), PNG frames (quick).
add_executable(view_frame_tests view/stats_log_test.cpp view/scripted_input_test.cpp view/png_file_test.cpp view/storm_test.cpp)
target_link_libraries(view_frame_tests PRIVATE meadow_viewer GTest::gtest_main nlohmann_json::nlohmann_json stb meadow_warnings)
target_include_directories(view_frame_tests PRIVATE /usr/include/stb)
gtest_discover_tests(view_frame_tests PROPERTIES LABELS quick DISCOVERY_TIMEOUT 30)

# The viewer itself, headless on llvmpipe, on scenes cooked by the tests.
# And in a window under Xvfb (view/window_test.cpp): the panel (F1) is drawn there alone.
add_executable(view_headless_tests view/headless_test.cpp view/effects_test.cpp view/reload_test.cpp view/responsive_test.cpp
               view/window_test.cpp view/smoke_test.cpp view/boats_test.cpp view/thinning_view_test.cpp
               view/headless_util.cpp view/default_scene.cpp cook/cook_fixture.cpp view/alpha_mask_gl_test.cpp)

# Golden images of the default scene (see view/golden_test.cpp; scripts/bless_goldens.sh).
add_executable(view_golden_tests view/golden_test.cpp view/default_scene.cpp cook/cook_fixture.cpp)
target_link_libraries(view_golden_tests PRIVATE meadow_cook GTest::gtest_main nlohmann_json::nlohmann_json stb meadow_warnings)
target_include_directories(view_golden_tests PRIVATE /usr/include/stb)
target_compile_definitions(view_golden_tests PRIVATE MEADOW_VIEW_EXE="$<TARGET_FILE:meadow-view>"
                           MEADOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}" MEADOW_GOLDEN_OUT="${CMAKE_BINARY_DIR}/golden")
add_dependencies(view_golden_tests meadow-view)
gtest_discover_tests(view_golden_tests PROPERTIES LABELS golden TIMEOUT 600 DISCOVERY_TIMEOUT 30)
target_link_libraries(view_headless_tests PRIVATE meadow_cook meadow_runtime meadow_viewer GTest::gtest_main nlohmann_json::nlohmann_json stb meadow_warnings)
target_include_directories(view_headless_tests PRIVATE /usr/include/stb)
target_compile_definitions(view_headless_tests PRIVATE MEADOW_VIEW_EXE="$<TARGET_FILE:meadow-view>"
                           MEADOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}" MEADOW_GOLDEN_OUT="${CMAKE_BINARY_DIR}/golden")
add_dependencies(view_headless_tests meadow-view)
gtest_discover_tests(view_headless_tests PROPERTIES LABELS headless TIMEOUT 600 DISCOVERY_TIMEOUT 30)

# Blender: real Blender, headless (scripts/setup.sh installs it).
find_program(MEADOW_BLENDER blender)
if(MEADOW_BLENDER)
  foreach(t export_reproduces_committed broken_conventions moved_tree author_deterministic addon
            export_only_what_changed export_warnings camera_bounds balloon_flight emitters rigs lamp_fixtures)
    add_test(NAME blender.${t}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_blender_tests.py
                     ${CMAKE_SOURCE_DIR} $<TARGET_FILE_DIR:meadow-cook> ${t})
    set_tests_properties(blender.${t} PROPERTIES LABELS blender TIMEOUT 1200 ENVIRONMENT "BLENDER=${MEADOW_BLENDER}")
  endforeach()
endif()

# Fuzz targets' replays of their seeds and regressions (and, with MEADOW_FUZZ, the fuzzers).
add_subdirectory(fuzz)

# Every shared shader file (shaders/*.glsl) compiles included on its own, and twice: it includes
# what it needs and has an include guard (cmake/check_shader_includes.cmake).
if(GLSLANG_VALIDATOR)
  add_test(NAME shader_includes
           COMMAND ${CMAKE_COMMAND} -DVALIDATOR=${GLSLANG_VALIDATOR} -DINTERFACE=${CMAKE_SOURCE_DIR}/shaders/interface.h
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/shader_includes -P ${CMAKE_SOURCE_DIR}/cmake/check_shader_includes.cmake)
  set_tests_properties(shader_includes PROPERTIES LABELS quick)
endif()

# The size limits (scripts/check_sizes.py): no function in viewer/ or pipeline/ past 80 lines,
# no file past 700, but those recorded in scripts/size_baseline.txt, which may not grow.
add_test(NAME size_limits COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_sizes.py)
set_tests_properties(size_limits PROPERTIES LABELS quick)
