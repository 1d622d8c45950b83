# cmake -P check_shader.cmake: compiles one stage with glslangValidator exactly as the viewer
# will hand it to GL (version line + interface header + source), so a shader error fails the
# build with the file and line. Arguments: -DVALIDATOR -DINTERFACE -DSHADER -DSTAMP
file(READ "${INTERFACE}" interface)
file(READ "${SHADER}" src)
get_filename_component(name "${SHADER}" NAME)
get_filename_component(ext "${SHADER}" LAST_EXT)
string(LENGTH "${interface}" n)
set(tmp "${STAMP}.${name}")
file(WRITE "${tmp}" "#version 450 core\n${interface}\n#line 1\n${src}")
execute_process(COMMAND "${VALIDATOR}" "${tmp}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  string(REPLACE "${tmp}" "${SHADER}" out "${out}")
  message(FATAL_ERROR "shader ${SHADER} does not compile:\n${out}${err}")
endif()
file(WRITE "${STAMP}" "ok\n")
