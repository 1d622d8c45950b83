// Bad input end to end (#12): the real programs on broken inputs. Each case builds its input in
// a fresh folder (usually the small scene of cook_fixture.h, then broken), runs meadow-cook,
// meadow-pack or meadow-view, and expects an exit code (docs/cli.md: 0 ok, 1 bad input, 2 usage,
// 3 output or I/O failure) and messages that name the file and, for text, the line or the
// JSON pointer. A run that dies from a signal or hangs fails whatever it printed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <functional>
#include <sstream>
#include <thread>

#include "cook_fixture.h"

using namespace meadow::test;

namespace {

enum class Program { Cook, Pack, View };

struct Ran {
  int rc = -1;      // exit status, -1 when it did not exit
  int signal = 0;   // the signal that ended it
  bool hung = false;
  std::string err;
};

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs `exe args` with `env` added, stdout and stderr into files under `dir`; killed after
// `timeout_s`. No shell, so a signal is seen as a signal.
Ran run_program(const std::string& exe, const std::vector<std::string>& args, const fs::path& dir,
                const std::vector<std::string>& env = {}, int timeout_s = 120) {
  const fs::path out = dir / "stdout", err = dir / "stderr";
  std::vector<std::string> all = {exe};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_copy = env;
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr)) ::_exit(126);
    for (auto& e : env_copy) ::putenv(e.data());
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  Ran r;
  if (pid < 0) return r;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeout_s);
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.hung = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) r.rc = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.err = read_text(err);
  return r;
}

// --- setting up inputs ---------------------------------------------------------------------

struct Setup {
  std::vector<std::string> args;
  int line = 0;  // stands for {line} in the expected messages
};

fs::path scene_in(const fs::path& d) { return write_small_scene(d / "in"); }

// Replaces the first `from` in `file` with `to`; returns the line it is on.
int replace_in(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = read_text(file);
  const size_t at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << from << "' is not in " << file;
    return 0;
  }
  text.replace(at, from.size(), to);
  write_text(file, text);
  return 1 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
}

// Cuts `file` after the first `marker`, plus `keep` more bytes: a file cut short.
int cut_after(const fs::path& file, const std::string& marker, size_t keep) {
  std::string text = read_text(file);
  const size_t at = text.find(marker);
  if (at == std::string::npos) {
    ADD_FAILURE() << "'" << marker << "' is not in " << file;
    return 0;
  }
  text.resize(at + marker.size() + keep);
  write_text(file, text);
  return 1 + int(std::count(text.begin(), text.end(), '\n'));
}

// A one-triangle model cooked by the real cooker into `d/packs` (model.mpk and scene.mpk).
fs::path cooked_packs(const fs::path& d) {
  write_text(d / "model/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  fs::create_directories(d / "cook");
  Ran r = run_program(MEADOW_COOK_EXE, {(d / "model/tri.obj").string(), "-o", (d / "packs").string()}, d / "cook");
  EXPECT_EQ(r.rc, 0) << r.err;
  return d / "packs";
}

// Writes `version` over the format version of a pack's header (FileHeader::version).
void patch_version(const fs::path& pack, uint32_t version) {
  std::vector<uint8_t> bytes = read_bytes(pack);
  ASSERT_GE(bytes.size(), sizeof(meadow::pack::FileHeader));
  std::memcpy(bytes.data() + offsetof(meadow::pack::FileHeader, version), &version, sizeof version);
  std::ofstream(pack, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(bytes.data()), long(bytes.size()));
}

// A PNG whose header claims `w` x `h` (stb_image_write cannot write a 0-pixel image).
void write_png_header(const fs::path& p, uint32_t w, uint32_t h) {
  auto be32 = [](std::string& s, uint32_t v) {
    for (int i = 3; i >= 0; --i) s += char(v >> (8 * i) & 0xFF);
  };
  std::string ihdr = "IHDR";
  be32(ihdr, w);
  be32(ihdr, h);
  ihdr += std::string("\x08\x06\x00\x00\x00", 5);  // 8-bit RGBA, no interlace
  std::string png = "\x89PNG\r\n\x1a\n";
  be32(png, 13);
  png += ihdr;
  be32(png, 0);  // CRC: stb does not check it
  png += std::string("\0\0\0\0IEND\xAE\x42\x60\x82", 12);
  write_text(p, png);
}

std::vector<std::string> cook_args(const fs::path& input, const fs::path& d) {
  return {input.string(), "-o", (d / "out").string()};
}

// --- the cases -------------------------------------------------------------------------------

struct Case {
  const char* name;
  Program program;
  std::function<Setup(const fs::path& d)> setup;
  int exit_code;
  std::vector<std::string> messages;  // each must be in stderr; {d} is the case's folder
  bool needs_non_root = false;        // a permission check that root passes
};

std::ostream& operator<<(std::ostream& o, const Case& c) { return o << c.name; }

const std::vector<Case>& cook_cases() {
  static const std::vector<Case> cases = {
      // OBJ and MTL. A file cut short at a line's end cannot be told from a whole one; one cut
      // in a line, or before any face, can.
      {"ObjCutInAFace", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         return Setup{cook_args(s, d), cut_after(d / "in/static.obj", "\nf 1/1 22/22", 0)};
       },
       1, {"{d}/in/static.obj:{line}: error: a face needs at least 3 corners, this one has 2 (the file ends in the "
           "middle of this line: is it cut short?)"}},
      {"ObjCutInTheVertices", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         return Setup{cook_args(s, d), cut_after(d / "in/static.obj", "\nvt 1", 0)};
       },
       1, {"{d}/in/static.obj:{line}: error: a texture coordinate (vt) needs 2 numbers, this one has 1 (the file "
           "ends in the middle of this line: is it cut short?)"}},
      {"ObjCutBeforeItsFaces", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         cut_after(d / "in/static.obj", "\nusemtl Grass\n", 0);
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/static.obj: error: no faces (f lines), so nothing to cook"}},
      {"ObjInUtf16", Program::Cook,
       [](const fs::path& d) {
         std::string text = "\xFE\xFF";
         for (char c : std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")) text += {'\0', c};
         write_text(d / "in/model.obj", text);
         return Setup{cook_args(d / "in/model.obj", d)};
       },
       1, {"{d}/in/model.obj: error: the file is UTF-16 text; save it as UTF-8"}},
      {"ObjEmpty", Program::Cook,
       [](const fs::path& d) {
         write_text(d / "in/model.obj", "");
         return Setup{cook_args(d / "in/model.obj", d)};
       },
       1, {"{d}/in/model.obj: error: the file is empty"}},
      {"MissingMtl", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         fs::remove(d / "in/static.mtl");
         return Setup{cook_args(s, d)};
       },
       0, {"{d}/in/static.obj:1: warning: material library 'static.mtl' not found; its materials become flat grey"}},
      // Textures: a bad one is a warning and a checker, as a missing one is (docs/scene-format.md).
      {"TextureNotAnImage", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         write_text(d / "in/textures/grass.png", "this is not a PNG\n");
         return Setup{cook_args(s, d)};
       },
       0, {"{d}/in/textures/grass.png: warning: cannot decode texture: unknown image type"}},
      {"TextureOf0x0", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         write_png_header(d / "in/textures/grass.png", 0, 0);
         return Setup{cook_args(s, d)};
       },
       0, {"{d}/in/textures/grass.png: warning: cannot decode texture: 0-pixel image"}},
      {"TextureOf100000x1", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         write_png(d / "in/textures/grass.png", 100000, 1, [](int x, int) { return 0xFF000000u | uint32_t(x & 0xFF); });
         return Setup{cook_args(s, d)};
       },
       0, {"{d}/in/textures/grass.png: warning: texture size 100000x1 is out of range (1 to 16384 px a side)"}},
      {"TextureEmptyFile", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         write_text(d / "in/textures/grass.png", "");
         return Setup{cook_args(s, d)};
       },
       0, {"{d}/in/textures/grass.png: warning: cannot decode texture: the file is empty"}},

      // scene.json.
      {"SceneWrongType", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, R"("sample_rate": 2)", R"("sample_rate": "2")");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /groups/balloon/path/sample_rate: expected a number"}},
      {"SceneMissingRequiredField", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, R"("position": [-30, 0, 20], )", "");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /groups/trees/instances/0: missing \"position\""}},
      {"SceneNaNPosition", Program::Cook,  // JSON has no NaN: a syntax error, with its line
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         return Setup{cook_args(s, d), replace_in(s, "[-30, 0, 20]", "[-30, NaN, 20]")};
       },
       1, {"{d}/in/scene.json:{line}: error: syntax error while parsing value - invalid literal"}},
      {"SceneNumberTooLargeForADouble", Program::Cook,  // 1e999 is JSON, but no double holds it
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         return Setup{cook_args(s, d), replace_in(s, "[-30, 0, 20]", "[-30, 1e999, 20]")};
       },
       1, {"{d}/in/scene.json:{line}: error: number overflow parsing '1e999'"}},
      {"SceneNumberTooLargeForAFloat", Program::Cook,  // a double, but infinity as a float
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, "[-30, 0, 20]", "[-30, 1e39, 20]");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /groups/trees/instances/0/position/1: value 1e+39 is outside [-1e+30, 1e+30]"}},
      {"SceneTreesGroupNotAnObjectWithWind", Program::Cook,  // once aborted on the wind's key
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, R"("trees": {)", R"("trees": 0, "old_trees": {)");
         replace_in(s, R"("tour": {)", R"("wind": {"strength": 1}, "tour": {)");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /groups/trees: expected an object"}},
      {"SceneUnknownPrototype", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, R"({"prototype": "oak")", R"({"prototype": "elm")");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /groups/trees/instances/0/prototype: no prototype named 'elm'"}},
      {"SceneEmpty", Program::Cook,
       [](const fs::path& d) {
         write_text(d / "in/scene.json", "");
         return Setup{cook_args(d / "in/scene.json", d)};
       },
       1, {"{d}/in/scene.json:1: error: syntax error while parsing value - unexpected end of input"}},
      {"SceneIsAFolder", Program::Cook,
       [](const fs::path& d) {
         fs::create_directories(d / "in/scene.json");
         return Setup{cook_args(d / "in/scene.json", d)};
       },
       1, {"{d}/in/scene.json: error: cannot open scene description: is a folder"}},
      // scene.json: where the camera may go (#13).
      {"SceneCameraBoundsInverted", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, R"("camera": {"position": [27, 8, -3.5], "target": [0, 2, 0]})",
                    R"("camera": {"bounds": {"min": [-40, 50, -40], "max": [40, 30, 40]}})");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /camera/bounds/min/1: min y 50.0 is greater than max y 30.0"}},
      {"SceneCameraBoundsTooLargeForAFloat", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, R"("camera": {"position": [27, 8, -3.5], "target": [0, 2, 0]})",
                    R"("camera": {"bounds": {"min": [-40, -5, -40], "max": [40, 1e39, 40]}})");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /camera/bounds/max/1: value 1e+39 is outside [-1e+30, 1e+30]"}},
      {"SceneCameraClearanceNegative", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, R"("camera": {"position": [27, 8, -3.5], "target": [0, 2, 0]})",
                    R"("camera": {"clearance": -0.5})");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /camera/clearance: value -0.5 is outside [0, 10000]"}},
      {"SceneGroundObjectMissing", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         replace_in(s, R"("static": {"sources": ["static.obj"]})",
                    R"("static": {"sources": ["static.obj"], "ground": ["Terrain", "Meadow"]})");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /groups/static/ground/1: no object named 'Meadow' in the static sources (static.obj)"}},
      {"SceneSourceIsAFolder", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         fs::remove(d / "in/static.obj");
         fs::create_directories(d / "in/static.obj");
         return Setup{cook_args(s, d)};
       },
       1, {"{d}/in/scene.json: error: at /groups/static/sources/0: 'static.obj' is a folder, not a file"}},
      {"ModelIsAFolder", Program::Cook,
       [](const fs::path& d) {
         fs::create_directories(d / "in/model.obj");
         return Setup{cook_args(d / "in/model.obj", d)};
       },
       1, {"{d}/in/model.obj: error: is a folder, not a file"}},
      {"GlbModelIsAFolder", Program::Cook,
       [](const fs::path& d) {
         fs::create_directories(d / "in/model.glb");
         return Setup{cook_args(d / "in/model.glb", d)};
       },
       1, {"{d}/in/model.glb: error: is a folder, not a file"}},

      // Output that cannot be written.
      {"OutputUnderARegularFile", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         write_text(d / "file", "x");
         return Setup{{s.string(), "-o", (d / "file/out").string()}};
       },
       3, {"{d}/file/out: error: cannot create output folder: Not a directory"}},
      {"OutputIsARegularFile", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         write_text(d / "file", "x");
         return Setup{{s.string(), "-o", (d / "file").string()}};
       },
       3, {"{d}/file: error: cannot create output folder: Not a directory"}},
      // A folder nobody may create files in, even root: /proc/self.
      {"OutputFolderNotWritable", Program::Cook,
       [](const fs::path& d) { return Setup{{scene_in(d).string(), "-o", "/proc/self"}}; },
       3, {"/proc/self/", ": error: cannot create a temporary file for /proc/self/"}},
      {"OutputFolderReadOnly", Program::Cook,
       [](const fs::path& d) {
         const fs::path s = scene_in(d);
         fs::create_directories(d / "out");
         fs::permissions(d / "out", fs::perms::owner_read | fs::perms::owner_exec);
         return Setup{cook_args(s, d)};
       },
       3, {"{d}/out/", ": error: cannot create a temporary file for {d}/out/", "Permission denied"}, true},
      {"ReportUnderARegularFile", Program::Cook,
       [](const fs::path& d) {
         Setup s{cook_args(scene_in(d), d)};
         write_text(d / "file", "x");
         s.args.insert(s.args.end(), {"--report", (d / "file/report.json").string()});
         return s;
       },
       3, {"{d}/file/report.json: error: cannot write the report"}},
      {"DepfileUnderARegularFile", Program::Cook,
       [](const fs::path& d) {
         Setup s{cook_args(scene_in(d), d)};
         write_text(d / "file", "x");
         s.args.insert(s.args.end(), {"--depfile", (d / "file/scene.d").string()});
         return s;
       },
       3, {"{d}/file/scene.d: error: cannot write the depfile"}},
      {"StampUnderARegularFile", Program::Cook,
       [](const fs::path& d) {
         Setup s{cook_args(scene_in(d), d)};
         write_text(d / "file", "x");
         s.args.insert(s.args.end(), {"--stamp", (d / "file/stamp").string()});
         return s;
       },
       3, {"{d}/file/stamp: error: cannot write the stamp file"}},
  };
  return cases;
}

const std::vector<Case>& pack_cases() {
  static const std::vector<Case> cases = {
      {"EmptyPack", Program::Pack,
       [](const fs::path& d) {
         write_text(d / "empty.mpk", "");
         return Setup{{"validate", (d / "empty.mpk").string()}};
       },
       1, {"{d}/empty.mpk: error: file is 0 bytes, shorter than the 64-byte header"}},
      {"PackIsAFolder", Program::Pack,
       [](const fs::path& d) {
         fs::create_directories(d / "folder.mpk");
         return Setup{{"validate", (d / "folder.mpk").string()}};
       },
       1, {"{d}/folder.mpk: error: not a regular file"}},
      {"PackOfAnotherVersion", Program::Pack,
       [](const fs::path& d) {
         const fs::path packs = cooked_packs(d);
         patch_version(packs / "model.mpk", meadow::pack::kFormatVersion + 1);
         return Setup{{"validate", (packs / "model.mpk").string(), (packs / "scene.mpk").string()}};
       },
       1, {"{d}/packs/model.mpk: error: format version " + std::to_string(meadow::pack::kFormatVersion + 1) + " is not supported (this reader reads version " + std::to_string(meadow::pack::kFormatVersion) + "): it is newer"}},
      {"PackOfAnotherVersionInfo", Program::Pack,
       [](const fs::path& d) {
         const fs::path packs = cooked_packs(d);
         patch_version(packs / "model.mpk", 1);
         return Setup{{"info", (packs / "model.mpk").string()}};
       },
       1, {"{d}/packs/model.mpk: error: format version 1 is not supported (this reader reads version " + std::to_string(meadow::pack::kFormatVersion) + "): cook it again"}},
  };
  return cases;
}

const std::vector<std::string> kHeadless = {"--headless", "--size", "64x36"};

std::vector<std::string> view_args(const fs::path& scene) {
  std::vector<std::string> a = {scene.string()};
  a.insert(a.end(), kHeadless.begin(), kHeadless.end());
  return a;
}

// The viewer given `text` as its --views file.
Setup views_file(const fs::path& d, const std::string& text) {
  write_text(d / "views.txt", text);
  std::vector<std::string> a = view_args(d / "packs");
  a.insert(a.end(), {"--views", (d / "views.txt").string()});
  return Setup{a};
}

const std::vector<Case>& view_cases() {
  static const std::vector<Case> cases = {
      {"ScenePackOfAnotherVersion", Program::View,
       [](const fs::path& d) {
         const fs::path packs = cooked_packs(d);
         patch_version(packs / "scene.mpk", meadow::pack::kFormatVersion + 1);
         return Setup{view_args(packs)};
       },
       1, {"{d}/packs/scene.mpk: error: format version " + std::to_string(meadow::pack::kFormatVersion + 1) + " is not supported"}},
      {"ModelPackOfAnotherVersion", Program::View,
       [](const fs::path& d) {
         const fs::path packs = cooked_packs(d);
         patch_version(packs / "model.mpk", meadow::pack::kFormatVersion + 1);
         return Setup{view_args(packs)};
       },
       1, {"{d}/packs/model.mpk: error: format version " + std::to_string(meadow::pack::kFormatVersion + 1) + " is not supported"}},
      {"EmptyScenePack", Program::View,
       [](const fs::path& d) {
         const fs::path packs = cooked_packs(d);
         write_text(packs / "scene.mpk", "");
         return Setup{view_args(packs / "scene.mpk")};
       },
       1, {"{d}/packs/scene.mpk: error: file is 0 bytes"}},
      {"EmptyModelPack", Program::View,
       [](const fs::path& d) {
         const fs::path packs = cooked_packs(d);
         write_text(packs / "model.mpk", "");
         return Setup{view_args(packs)};
       },
       1, {"{d}/packs/model.mpk: error: file is 0 bytes"}},
      // A source is cooked first; the cooker's message comes through and the viewer exits 1.
      {"EmptySceneJsonSource", Program::View,
       [](const fs::path& d) {
         write_text(d / "in/scene.json", "");
         return Setup{view_args(d / "in/scene.json")};
       },
       1, {"{d}/in/scene.json:1: error: syntax error", "meadow-view: error: cannot cook {d}/in/scene.json (meadow-cook exit 1)"}},
      {"EmptyObjSource", Program::View,
       [](const fs::path& d) {
         write_text(d / "in/model.obj", "");
         return Setup{view_args(d / "in/model.obj")};
       },
       1, {"{d}/in/model.obj: error: the file is empty", "meadow-view: error: cannot cook {d}/in/model.obj"}},
      // --views: each camera on its line, the bad one named by its line (a usage error).
      {"ViewsFileWithABadLine", Program::View,
       [](const fs::path& d) { return views_file(d, "27,8,-3.5:0,2,0\n# from the east\n  1,2:3,4,5  \n"); },
       2, {"meadow-view: error: {d}/views.txt:3: a view needs X,Y,Z:TX,TY,TZ, not '1,2:3,4,5'"}},
      {"ViewsFileWithNoViews", Program::View, [](const fs::path& d) { return views_file(d, "# nothing yet\n\n"); },
       2, {"meadow-view: error: {d}/views.txt: no views in the file"}},
  };
  return cases;
}

std::string expand(std::string s, const fs::path& d, int line) {
  for (size_t at; (at = s.find("{d}")) != std::string::npos;) s.replace(at, 3, d.string());
  for (size_t at; (at = s.find("{line}")) != std::string::npos;) s.replace(at, 6, std::to_string(line));
  return s;
}

const char* exe_of(Program p) {
  switch (p) {
    case Program::Cook: return MEADOW_COOK_EXE;
    case Program::Pack: return MEADOW_PACK_EXE;
    case Program::View: return MEADOW_VIEW_EXE;
  }
  return "";
}

void run_case(const Case& c) {
  if (c.needs_non_root && ::geteuid() == 0)
    GTEST_SKIP() << "runs as root, which may write into a read-only folder; OutputFolderNotWritable covers it";
  const fs::path d = fs::path(::testing::TempDir()) / "meadow_bad_input" / c.name;
  fs::remove_all(d);
  fs::create_directories(d);
  const Setup s = c.setup(d);
  ASSERT_FALSE(::testing::Test::HasFailure()) << "setting up " << c.name;
  // The viewer cooks a source into its cache: keep it in the case's folder. Under the asan
  // preset, leaks are not checked in the viewer (Mesa's EGL leaves a few; see headless_util.cpp).
  std::vector<std::string> env = {"XDG_CACHE_HOME=" + (d / "cache").string()};
  if (c.program == Program::View) {
    const char* asan = std::getenv("ASAN_OPTIONS");
    env.push_back(std::string("ASAN_OPTIONS=") + (asan ? asan : "") + ":detect_leaks=0");
  }
  Ran r = run_program(exe_of(c.program), s.args, d, env);
  if (c.needs_non_root) fs::permissions(d / "out", fs::perms::owner_all);
  EXPECT_EQ(r.signal, 0) << c.name << " died from signal " << r.signal << " (" << strsignal(r.signal) << "):\n" << r.err;
  EXPECT_FALSE(r.hung) << c.name << " did not finish";
  EXPECT_EQ(r.rc, c.exit_code) << r.err;
  for (const std::string& m : c.messages) {
    const std::string want = expand(m, d, s.line);
    EXPECT_NE(r.err.find(want), std::string::npos) << "expected \"" << want << "\" in:\n" << r.err;
  }
  // Bad input cooks nothing (an output failure may come after the packs: the report's).
  if (c.program == Program::Cook && c.exit_code == 1 && fs::is_directory(d / "out")) {
    for (const auto& e : fs::recursive_directory_iterator(d / "out")) {
      EXPECT_NE(e.path().extension(), ".mpk") << e.path() << " written by a failed cook";
    }
  }
}

class BadInput : public ::testing::TestWithParam<Case> {};
class BadInputView : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitCodeAndMessage) { run_case(GetParam()); }
TEST_P(BadInputView, ExitCodeAndMessage) { run_case(GetParam()); }

std::string case_name(const ::testing::TestParamInfo<Case>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Cook, BadInput, ::testing::ValuesIn(cook_cases()), case_name);
INSTANTIATE_TEST_SUITE_P(Pack, BadInput, ::testing::ValuesIn(pack_cases()), case_name);
INSTANTIATE_TEST_SUITE_P(View, BadInputView, ::testing::ValuesIn(view_cases()), case_name);

}  // namespace
