find_package(GTest REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

# Pack format: fast, the inner loop (`ctest -L quick`).
add_executable(pack_tests
  pack/sample_pack.cpp
  pack/golden_test.cpp
  pack/reader_test.cpp
  pack/writer_test.cpp
  pack/tool_test.cpp)
target_link_libraries(pack_tests PRIVATE meadow_pack GTest::gtest_main
                      nlohmann_json::nlohmann_json meadow_warnings)
target_compile_definitions(pack_tests PRIVATE
  MEADOW_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  MEADOW_PACK_EXE="$<TARGET_FILE:meadow-pack>")
add_dependencies(pack_tests meadow-pack)
gtest_discover_tests(pack_tests PROPERTIES LABELS "quick;pack" DISCOVERY_TIMEOUT 30)
