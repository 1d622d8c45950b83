#include "shader_blocks.h"

#include <string>
#include <type_traits>

namespace meadow::view {

namespace {

// Compares where the driver puts each member of one block of a program with where C++ does,
// keeping the first difference.
struct LayoutCheck {
  GLuint program;
  GLenum interface;  // GL_UNIFORM or GL_BUFFER_VARIABLE
  std::string error;

  // A property of the resource `name` (its offset, its stride), or -1 when the program has none
  // of that name.
  GLint gl_property(const std::string& name, GLenum property) const {
    const GLuint index = glGetProgramResourceIndex(program, interface, name.c_str());
    if (index == GL_INVALID_INDEX) return -1;
    GLint value = -1;
    glGetProgramResourceiv(program, interface, index, 1, &property, 1, nullptr, &value);
    return value;
  }
  void expect(const std::string& name, GLenum property, size_t cxx) {
    const GLint gl = gl_property(name, property);
    if (error.empty() && gl != GLint(cxx))
      error = name + (property == GL_OFFSET ? " is at byte " : " has a stride of ") + std::to_string(gl) +
              " in GLSL but " + std::to_string(cxx) + " in C++";
  }
  void member(const std::string& name, size_t cxx_offset) { expect(name, GL_OFFSET, cxx_offset); }
  // An array: GL names one of vectors or matrices by its first element, with a stride, and one
  // of structs by each element's members (here the first two elements').
  template <class T>
  void array(const std::string& name, size_t cxx_offset) {
    if constexpr (std::is_same_v<T, glsl::PointLight>) {
      for (size_t i = 0; i < 2; ++i) {
        const std::string element = name + "[" + std::to_string(i) + "].";
        const size_t at = cxx_offset + i * sizeof(T);
#define MEADOW_CHECK_FIELD(type, field) member(element + #field, at + offsetof(glsl::PointLight, field));
        MEADOW_POINT_LIGHT_FIELDS(MEADOW_CHECK_FIELD, )
#undef MEADOW_CHECK_FIELD
      }
    } else {
      member(name + "[0]", cxx_offset);
      expect(name + "[0]", GL_ARRAY_STRIDE, sizeof(T));
    }
  }
};

}  // namespace

bool check_block_layouts(GLuint program, std::string& error) {
  LayoutCheck frame{program, GL_UNIFORM, {}};
#define MEADOW_CHECK_FIELD(type, name) frame.member(#name, offsetof(FrameUniforms, name));
#define MEADOW_CHECK_ARRAY(type, name, n) frame.array<glsl::type>(#name, offsetof(FrameUniforms, name));
  MEADOW_FRAME_FIELDS(MEADOW_CHECK_FIELD, MEADOW_CHECK_ARRAY)
#undef MEADOW_CHECK_FIELD
#undef MEADOW_CHECK_ARRAY
  LayoutCheck pass{program, GL_UNIFORM, {}};
#define MEADOW_CHECK_FIELD(type, name) pass.member(#name, offsetof(PassUniforms, name));
  MEADOW_PASS_FIELDS(MEADOW_CHECK_FIELD, )
#undef MEADOW_CHECK_FIELD
  LayoutCheck material{program, GL_UNIFORM, {}};
#define MEADOW_CHECK_FIELD(type, name) material.member("Material." #name, offsetof(MaterialUniforms, name));
  MEADOW_MATERIAL_FIELDS(MEADOW_CHECK_FIELD, )
#undef MEADOW_CHECK_FIELD
  // The batch table is an array of unknown length: its members, and its stride.
  LayoutCheck batch{program, GL_BUFFER_VARIABLE, {}};
#define MEADOW_CHECK_FIELD(type, name) batch.member("batches[0]." #name, offsetof(BatchData, name));
  MEADOW_BATCH_FIELDS(MEADOW_CHECK_FIELD, )
#undef MEADOW_CHECK_FIELD
  batch.expect("batches[0].quant_offset", GL_TOP_LEVEL_ARRAY_STRIDE, sizeof(BatchData));
  for (const LayoutCheck* c : {&frame, &pass, &material, &batch})
    if (!c->error.empty()) {
      error = "shader block layouts differ: " + c->error;
      return false;
    }
  return true;
}

}  // namespace meadow::view
