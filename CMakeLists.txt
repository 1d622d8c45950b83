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

add_library(meadow_warnings INTERFACE)
target_compile_options(meadow_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${MEADOW_WARNINGS_AS_ERRORS}>:-Werror>)

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/meadow/version.h @ONLY)
add_library(meadow_version INTERFACE)
target_include_directories(meadow_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

add_subdirectory(pipeline)

if(MEADOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
