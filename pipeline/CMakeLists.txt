add_subdirectory(pack)
add_subdirectory(tools)
