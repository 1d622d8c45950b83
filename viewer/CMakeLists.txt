# meadow-view: the OpenGL 4.5 viewer. The runtime scene (no GL) is a library of its own so
# tests can drive it; glad's loader is generated here at build time; shaders are checked with
# glslangValidator and embedded.
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB_VIEW REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(OPENAL REQUIRED IMPORTED_TARGET openal)  # thunder (src/audio.cpp)
# The window's panel (src/panel.cpp): Debian's static Dear ImGui with its GLFW and OpenGL 3
# backends; an imported target, so its headers are system headers (no -Werror on them).
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(PNG REQUIRED)  # screenshots and captured frames
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
# glad 2 generates offline only with Debian's own python3 (see DESIGN.md).
find_program(MEADOW_GLAD_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

set(glad_dir ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${glad_dir}/src/gl.c ${glad_dir}/include/glad/gl.h
  COMMAND ${MEADOW_GLAD_PYTHON} -m glad --quiet --reproducible --api gl:core=4.5 --out-path ${glad_dir} c
  COMMENT "Generating the OpenGL 4.5 loader with glad"
  VERBATIM)
add_library(meadow_glad STATIC ${glad_dir}/src/gl.c)
target_include_directories(meadow_glad PUBLIC ${glad_dir}/include)
set_target_properties(meadow_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Shaders: each stage is compiled by glslangValidator as GL will see it, then embedded.
set(shader_dir ${CMAKE_SOURCE_DIR}/shaders)
set(shader_files mesh.vert mesh.frag mesh_edges.geom depth_opaque.frag depth_cutout.frag depth_coverage.frag sky.vert sky.frag
                 overlay.vert overlay.frag shadow_view.vert shadow_view.frag rain.vert rain.frag snow.vert snow.frag lightning.vert lightning.frag
                 lamp_depth.frag smoke.vert smoke.frag)
file(GLOB shader_includes CONFIGURE_DEPENDS ${shader_dir}/*.glsl)
set(shader_paths)
set(shader_stamps)
foreach(s IN LISTS shader_files)
  list(APPEND shader_paths ${shader_dir}/${s})
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/shaders/${s}.ok)
  add_custom_command(
    OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DVALIDATOR=${GLSLANG_VALIDATOR} -DINTERFACE=${shader_dir}/interface.h
            -DSHADER=${shader_dir}/${s} -DSTAMP=${stamp} -P ${CMAKE_SOURCE_DIR}/cmake/check_shader.cmake
    DEPENDS ${shader_dir}/${s} ${shader_dir}/interface.h ${shader_includes} ${CMAKE_SOURCE_DIR}/cmake/check_shader.cmake
            ${CMAKE_SOURCE_DIR}/cmake/shader_text.cmake
    COMMENT "Checking shader ${s}"
    VERBATIM)
  list(APPEND shader_stamps ${stamp})
endforeach()
set(shader_cpp ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp)
add_custom_command(
  OUTPUT ${shader_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${shader_cpp} -DINTERFACE=${shader_dir}/interface.h
          "-DSHADERS=${shader_paths}" -P ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${shader_paths} ${shader_stamps} ${shader_dir}/interface.h ${shader_includes} ${CMAKE_SOURCE_DIR}/cmake/embed_shaders.cmake
          ${CMAKE_SOURCE_DIR}/cmake/shader_text.cmake
  COMMENT "Embedding shaders"
  VERBATIM)

add_library(meadow_runtime STATIC src/runtime/runtime.cpp src/runtime/frame_state.cpp src/runtime/pipeline_desc.cpp src/runtime/cascades.cpp src/runtime/sky_light.cpp
            src/runtime/sources.cpp src/runtime/canopy.cpp
            src/runtime/reflectors.cpp src/runtime/storm.cpp src/runtime/lamp_shadows.cpp src/runtime/panel.cpp
            src/runtime/thinning.cpp src/runtime/alpha_mask.cpp)
target_include_directories(meadow_runtime PUBLIC src)
target_link_libraries(meadow_runtime PUBLIC meadow_pack glm::glm PRIVATE meadow_warnings)

add_library(meadow_viewer STATIC
  src/gl.cpp
  src/loader.cpp
  src/platform.cpp
  src/draw_list.cpp
  src/arguments.cpp
  src/drop_cook.cpp
  src/frame_recorder.cpp
  src/gpu_packs.cpp
  src/passes/cutout.cpp
  src/passes/groups.cpp
  src/passes/lightning.cpp
  src/passes/opaque.cpp
  src/passes/overlay.cpp
  src/passes/panel.cpp
  src/passes/prepass.cpp
  src/passes/precipitation.cpp
  src/passes/reflection.cpp
  src/passes/lamp_shadows.cpp
  src/passes/scene_programs.cpp
  src/passes/smoke.cpp
  src/passes/shadow_view.cpp
  src/passes/shadows.cpp
  src/passes/sky.cpp
  src/passes/sky_occluder.cpp
  src/panel.cpp
  src/png_file.cpp
  src/renderer.cpp
  src/scene_session.cpp
  src/scripted_input.cpp
  src/shader_blocks.cpp
  src/stats_log.cpp
  src/thunder.cpp
  src/audio.cpp
  src/stop.cpp
  src/view_controls.cpp
  src/viewer.cpp
  ${shader_cpp})
target_include_directories(meadow_viewer PUBLIC src PRIVATE ${CMAKE_SOURCE_DIR}/shaders /usr/include/stb)
target_link_libraries(meadow_viewer
  PUBLIC meadow_runtime meadow_glad meadow_cli
  PRIVATE PkgConfig::IMGUI glfw OpenGL::EGL OpenGL::GL nlohmann_json::nlohmann_json PkgConfig::STB_VIEW PkgConfig::OPENAL PNG::PNG meadow_version meadow_warnings)

add_executable(meadow-view src/main.cpp)
target_link_libraries(meadow-view PRIVATE meadow_viewer meadow_warnings)
