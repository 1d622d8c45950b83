find_package(nlohmann_json REQUIRED)

add_executable(meadow-pack meadow_pack.cpp)
target_link_libraries(meadow-pack PRIVATE meadow_pack meadow_cli nlohmann_json::nlohmann_json meadow_warnings)

add_executable(meadow-cook meadow_cook.cpp)
target_link_libraries(meadow-cook PRIVATE meadow_cook meadow_cli meadow_warnings)
