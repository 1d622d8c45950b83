# cmake -P check_shader.cmake: compiles one stage with glslangValidator exactly as the viewer
# will hand it to GL (see shader_text.cmake), so a shader error fails the build with the file
# and line. Arguments: -DVALIDATOR -DINTERFACE -DSHADER -DSTAMP
include(${CMAKE_CURRENT_LIST_DIR}/shader_text.cmake)
get_filename_component(name "${SHADER}" NAME)
set(tmp "${STAMP}.${name}")
meadow_shader_text(src "${INTERFACE}" "${SHADER}")
file(WRITE "${tmp}" "${src}")
execute_process(COMMAND "${VALIDATOR}" "${tmp}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  string(REPLACE "${tmp}" "${SHADER}" out "${out}")
  message(FATAL_ERROR "shader ${SHADER} does not compile:\n${out}${err}")
endif()
file(WRITE "${STAMP}" "ok\n")
