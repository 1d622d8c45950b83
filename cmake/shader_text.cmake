# meadow_shader_text(OUT INTERFACE SHADER): the text GL is handed for one stage: the version
# line, the interface header, then the stage's source with each `#include "topic.glsl"` line
# replaced by that file of shaders/ (code shared by several stages: lighting, shadows, fog,
# wind). A `#line` after each insertion keeps the driver's line numbers those of the stage.
function(meadow_shader_text out interface shader)
  file(READ "${interface}" iface)
  file(READ "${shader}" src)
  get_filename_component(dir "${shader}" DIRECTORY)
  string(REGEX MATCHALL "#include \"[A-Za-z0-9_]+\\.glsl\"" includes "${src}")
  list(REMOVE_DUPLICATES includes)
  foreach(directive IN LISTS includes)
    string(REGEX REPLACE "#include \"([A-Za-z0-9_]+\\.glsl)\"" "\\1" file "${directive}")
    if(NOT EXISTS "${dir}/${file}")
      message(FATAL_ERROR "${shader}: error: no shader include ${file}")
    endif()
    file(READ "${dir}/${file}" body)
    # The line after the directive, counted in the stage's own source.
    string(FIND "${src}" "${directive}" at)
    string(SUBSTRING "${src}" 0 ${at} before)
    string(REGEX MATCHALL "\n" newlines "${before}")
    list(LENGTH newlines n)
    math(EXPR next "${n} + 2")
    string(REPLACE "${directive}" "#line 1\n${body}\n#line ${next}" src "${src}")
  endforeach()
  set(${out} "#version 450 core\n${iface}\n#line 1\n${src}" PARENT_SCOPE)
endfunction()
