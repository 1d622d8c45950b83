# cmake -P embed_shaders.cmake: writes OUT (a .cpp) defining one string per shader stage file,
# each the interface header followed by the stage's source, as the GL driver will see it.
# Arguments: -DOUT=... -DINTERFACE=... -DSHADERS="a.vert;b.frag;..."
file(READ "${INTERFACE}" interface)
set(body "// Generated from shaders/ by cmake/embed_shaders.cmake. Do not edit.\n#include \"shader_sources.h\"\n\nnamespace meadow::view::shaders {\n")
foreach(path IN LISTS SHADERS)
  get_filename_component(name "${path}" NAME)
  string(REPLACE "." "_" ident "${name}")
  file(READ "${path}" src)
  string(APPEND body "const char* const ${ident} = R\"meadow(#version 450 core\n${interface}\n#line 1\n${src})meadow\";\n")
endforeach()
string(APPEND body "}  // namespace meadow::view::shaders\n")
file(WRITE "${OUT}.tmp" "${body}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
