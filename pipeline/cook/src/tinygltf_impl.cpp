// Debian ships tinygltf as a header plus a shared library whose class layout does not match the
// header as a C++20 program sees it (TinyGLTF's members land at other offsets, and the loader
// crashes in its destructor). Debian's README names the other supported route, used here: the
// implementation from Debian's own header, compiled once in this translation unit, against
// Debian's stb and nlohmann-json.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
