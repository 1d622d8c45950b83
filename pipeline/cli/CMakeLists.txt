# What the programs share: their command lines (include/meadow/cli/args.h, over CLI11,
# libcli11-dev) and their heap (include/meadow/cli/heap.h).
find_package(CLI11 CONFIG REQUIRED)
add_library(meadow_cli STATIC src/args.cpp src/heap.cpp)
target_include_directories(meadow_cli PUBLIC include)
target_link_libraries(meadow_cli PRIVATE CLI11::CLI11 meadow_warnings)
