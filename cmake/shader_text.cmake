# meadow_shader_text(OUT INTERFACE SHADER): the text GL is handed for one stage: the version
# line, the interface header, then the stage's source with each `#include "topic.glsl"` line
# replaced by that file of shaders/ (code shared by several stages: the frame block, lighting,
# shadows, fog, sky, wind, the sky occluder), whose own includes are replaced the same way. A
# file may thus arrive more than once; each shared file's include guard (#ifndef) keeps all but
# the first out, so a file includes what it needs and the order of includes does not matter. A
# `#line` after each insertion keeps the driver's line numbers those of the file around it.
function(meadow_shader_text out interface shader)
  file(READ "${shader}" src)
  get_filename_component(dir "${shader}" DIRECTORY)
  meadow_stage_text(text "${interface}" "${src}" "${dir}" "${shader}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# meadow_stage_text(OUT INTERFACE SRC DIR NAME): the same for a stage's text SRC, named NAME in
# errors, whose includes are files of DIR.
function(meadow_stage_text out interface src dir name)
  file(READ "${interface}" iface)
  _meadow_expand_includes(text "${src}" "${dir}" "${name}" 0)
  set(${out} "#version 450 core\n${iface}\n#line 1\n${text}" PARENT_SCOPE)
endfunction()

# _meadow_expand_includes(OUT SRC DIR FILE DEPTH): SRC (the text of FILE) with its includes
# replaced, recursively, by the files of DIR they name.
function(_meadow_expand_includes out src dir file depth)
  if(depth GREATER 8)
    message(FATAL_ERROR "${file}: error: shader includes nest more than 8 deep (does one include itself?)")
  endif()
  math(EXPR inner "${depth} + 1")
  # Line by line, counting the file's own lines (a CMake list would split at semicolons, so
  # the text is cut at each directive instead).
  set(text "")
  set(line 1)
  foreach(guard RANGE 64)  # at most 64 includes a file
    string(REGEX MATCH "#include \"([A-Za-z0-9_]+\\.glsl)\"" directive "${src}")
    if(NOT directive)
      string(APPEND text "${src}")
      break()
    endif()
    set(name "${CMAKE_MATCH_1}")
    string(FIND "${src}" "${directive}" at)
    string(SUBSTRING "${src}" 0 ${at} before)
    string(LENGTH "${directive}" n)
    math(EXPR rest_at "${at} + ${n}")
    string(SUBSTRING "${src}" ${rest_at} -1 src)
    string(REGEX MATCHALL "\n" newlines "${before}")
    list(LENGTH newlines count)
    math(EXPR line "${line} + ${count}")
    if(NOT EXISTS "${dir}/${name}")
      message(FATAL_ERROR "${file}:${line}: error: no shader include ${name}")
    endif()
    file(READ "${dir}/${name}" body)
    _meadow_expand_includes(body "${body}" "${dir}" "${dir}/${name}" ${inner})
    string(APPEND text "${before}#line 1\n${body}\n#line ${line}\n")
  endforeach()
  set(${out} "${text}" PARENT_SCOPE)
endfunction()
