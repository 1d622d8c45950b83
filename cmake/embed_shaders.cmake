# cmake -P embed_shaders.cmake: writes OUT (a .cpp) defining one string per shader stage file,
# each as the GL driver will see it (see shader_text.cmake).
# Arguments: -DOUT=... -DINTERFACE=... -DSHADERS="a.vert;b.frag;..."
include(${CMAKE_CURRENT_LIST_DIR}/shader_text.cmake)
set(body "// Generated from shaders/ by cmake/embed_shaders.cmake. Do not edit.\n#include \"shader_sources.h\"\n\nnamespace meadow::view::shaders {\n")
foreach(path IN LISTS SHADERS)
  get_filename_component(name "${path}" NAME)
  string(REPLACE "." "_" ident "${name}")
  meadow_shader_text(src "${INTERFACE}" "${path}")
  string(APPEND body "const char* const ${ident} = R\"meadow(${src})meadow\";\n")
endforeach()
string(APPEND body "}  // namespace meadow::view::shaders\n")
file(WRITE "${OUT}.tmp" "${body}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
