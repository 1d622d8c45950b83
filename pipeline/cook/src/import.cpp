// Which importer reads a model, and the loading of the OBJ importer's module.
#include <dlfcn.h>

#include <cstdlib>
#include <mutex>

#include "meadow/cook/source.h"
#include "obj_module.h"

namespace fs = std::filesystem;

namespace meadow::cook {

namespace {

struct ObjModule {
  ObjImportFn import = nullptr;
  std::string error;  // why it could not be loaded
};

// Where the module may be: MEADOW_OBJ_IMPORTER (a file), beside the running program, and
// where this build put it.
std::vector<fs::path> module_candidates() {
  std::vector<fs::path> out;
  if (const char* env = std::getenv("MEADOW_OBJ_IMPORTER"); env && *env) return {fs::path(env)};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back(exe.parent_path() / kObjModuleFile);
  out.push_back(fs::path(MEADOW_OBJ_MODULE_DIR) / kObjModuleFile);
  return out;
}

const ObjModule& obj_module() {
  static const ObjModule module = [] {
    ObjModule m;
    std::string tried;
    for (const fs::path& p : module_candidates()) {
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) {
        tried += (tried.empty() ? "" : ", ") + p.string();
        continue;
      }
      void* handle = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        const char* why = ::dlerror();
        m.error = "cannot load the OBJ importer " + p.string() + ": " + (why ? why : "unknown error");
        return m;
      }
      auto build = reinterpret_cast<ObjBuildFn>(::dlsym(handle, "meadow_obj_module_build"));
      auto import = reinterpret_cast<ObjImportFn>(::dlsym(handle, "meadow_obj_import"));
      if (!build || !import || std::string(build()) != obj_module_build()) {
        m.error = "the OBJ importer " + p.string() + " is from another build of Meadow (" +
                  (build ? build() : "no build identity") + ", this cooker is " + obj_module_build() + ")";
        ::dlclose(handle);
        return m;
      }
      m.import = import;  // kept loaded for the life of the process
      return m;
    }
    m.error = std::string("cannot find the OBJ importer ") + kObjModuleFile + " (looked for " + tried +
              "; MEADOW_OBJ_IMPORTER names it)";
    return m;
  }();
  return module;
}

}  // namespace

bool import_obj(const fs::path& path, SourceModel& out, Diagnostics& diags) {
  const ObjModule& m = obj_module();
  if (!m.import) {
    diags.error(path.string(), 0, m.error);
    return false;
  }
  return m.import(&path, &out, &diags);
}

bool import_model(const fs::path& path, SourceModel& out, Diagnostics& diags) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".obj") return import_obj(path, out, diags);
  if (ext == ".gltf" || ext == ".glb") return import_gltf(path, out, diags);
  diags.error(path.string(), 0, "unknown model format '" + ext + "' (expected .obj, .gltf or .glb)");
  return false;
}

}  // namespace meadow::cook
