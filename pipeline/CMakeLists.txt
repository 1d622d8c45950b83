add_subdirectory(pack)
add_subdirectory(cli)
add_subdirectory(cook)
add_subdirectory(tools)
