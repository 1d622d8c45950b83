# meadow_shader_text(OUT INTERFACE SHADER): the text GL is handed for one stage: the version
# line, the interface header, then the stage's source with each `#include "topic.glsl"` line
# replaced by that file of shaders/ (code shared by several stages: lighting, shadows, fog,
# wind). A `#line` after each insertion keeps the driver's line numbers those of the stage.
function(meadow_shader_text out interface shader)
  file(READ "${interface}" iface)
  file(READ "${shader}" src)
  get_filename_component(dir "${shader}" DIRECTORY)
  # Line by line, counting the stage's own lines (a CMake list would split at semicolons, so
  # the text is cut at each directive instead).
  set(text "")
  set(line 1)
  foreach(guard RANGE 64)  # at most 64 includes a stage
    string(REGEX MATCH "#include \"([A-Za-z0-9_]+\\.glsl)\"" directive "${src}")
    if(NOT directive)
      string(APPEND text "${src}")
      break()
    endif()
    set(file "${CMAKE_MATCH_1}")
    if(NOT EXISTS "${dir}/${file}")
      message(FATAL_ERROR "${shader}:${line}: error: no shader include ${file}")
    endif()
    string(FIND "${src}" "${directive}" at)
    string(SUBSTRING "${src}" 0 ${at} before)
    string(LENGTH "${directive}" n)
    math(EXPR rest_at "${at} + ${n}")
    string(SUBSTRING "${src}" ${rest_at} -1 src)
    string(REGEX MATCHALL "\n" newlines "${before}")
    list(LENGTH newlines count)
    math(EXPR line "${line} + ${count}")
    file(READ "${dir}/${file}" body)
    string(APPEND text "${before}#line 1\n${body}\n#line ${line}\n")
  endforeach()
  set(${out} "#version 450 core\n${iface}\n#line 1\n${text}" PARENT_SCOPE)
endfunction()
