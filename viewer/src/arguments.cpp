// meadow-view's command line: its usage and help, and the options (pipeline/cli) that fill
// ViewerSettings.
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "meadow/cli/args.h"
#include "meadow/pack/format.h"
#include "meadow/version.h"
#include "viewer.h"

namespace fs = std::filesystem;

namespace meadow::view {

namespace {

const char* kUsageText =
    "usage: meadow-view [SCENE_DIR|scene.mpk|SOURCE] [--headless] [--size WxH] [--frames N]\n"
    "                   [--screenshot FILE.png] [--capture DIR] [--stats FILE.json]\n"
    "                   [--camera X,Y,Z:TX,TY,TZ] [--views FILE] [--time SECONDS] [--fixed-dt S]\n"
    "                   [--seed N] [--press KEYS] [--hold KEYS] [--vsync on|off] [--msaa N|auto]\n"
    "                   [--shadow-size N|auto] [--reflections on|off]\n"
    "                   [--lamp-shadows on|off] [--smoke on|off] [--thinning on|off] [--wind S]\n"
    "       meadow-view --help | --version\n";

const char* kHelpText =
    "Shows a cooked Meadow scene (default: build_assets/countryside). A SOURCE (.obj, .gltf,\n"
    "   .glb, scene.json, or an export folder) is cooked first by meadow-cook into the\n"
    "   viewer's cache ($XDG_CACHE_HOME/meadow); an unchanged source is not cooked again.\n"
    "   A scene folder, pack or source dropped on the window opens the same way.\n"
    "\n"
    "  --headless           render through EGL without a window or X (frames and stats only)\n"
    "  --size WxH           framebuffer size (default 1280x720)\n"
    "  --frames N           stop after N frames (headless default 1; counted once loaded)\n"
    "  --screenshot F.png   write the last frame;  --capture DIR  write every frame\n"
    "  --stats F.json       timings, draw calls, triangles, fragments, memory\n"
    "  --camera P:T         start at position P looking at T (x,y,z each)\n"
    "  --views FILE         counted frame i from the camera on line i of FILE (P:T each;\n"
    "                       --frames defaults to their count); --stats lists each frame\n"
    "  --time S             start the clock at S seconds;  --fixed-dt S  advance S per frame\n"
    "  --press \"N F 7\"      press these keys, one per frame from the first\n"
    "  --hold \"W E\"         hold these keys down through every frame (to fly, to turn)\n"
    "  --seed N             seed for random effects;  --vsync on|off\n"
    "  --msaa N|auto        samples per pixel, 1 (off), 2, 4 or 8; alpha-cut leaves use\n"
    "                       alpha to coverage when N > 1 (default auto: 4 on a GPU, 1 on\n"
    "                       a software renderer such as llvmpipe)\n"
    "  --shadow-size N|auto texels per side of each of the 4 sun shadow cascades; 0 draws\n"
    "                       no shadows (default auto: 2048 on a GPU; on a software renderer\n"
    "                       1024, at most the starting frame's larger side as a power of two,\n"
    "                       at least 256)\n"
    "  --reflections on|off the lake mirrors the world around it (default on)\n"
    "  --lamp-shadows on|off the lamps and the campfire cast shadows (default on)\n"
    "  --smoke on|off       the scene's chimneys smoke and its fires burn (default on)\n"
    "  --thinning on|off    a dense forest draws fewer of its crowded trees far away (default on)\n"
    "  --wind S             the scene's wind times S, 0 to 2: the trees' sway, the lake's\n"
    "                       waves, the smoke's drift; 0 is calm, the trees at rest as Blender\n"
    "                       renders them (default 1)\n"
    "\n"
    "keys: W/A/S/D move, E up, R down, arrows turn, mouse looks while captured (TAB),\n"
    "      C prints the camera, 1 wireframe, 2 points, 3 solid, N day/night, F fog,\n"
    "      7/8 fog density up/down, L point lights, 5/6 turn the sun, P rain, T storm, K snow,\n"
    "      M the shadow cascades' depth maps, 0 tour, H overlay, F1 the panel (a window's),\n"
    "      Esc quits\n"
    "\n"
    "exit codes: 0 ok, 1 a pack could not be used (headless) or a GL error, 2 usage,\n"
    "            3 no OpenGL 4.5 context, 130/143 SIGINT/SIGTERM ended a frame or its output\n"
    "            half a second on (or came twice): nothing written\n";

bool parse_vec3(const std::string& s, glm::vec3& v) {
  float x, y, z;
  char c1, c2;
  std::istringstream in(s);
  if (!(in >> x >> c1 >> y >> c2 >> z) || c1 != ',' || c2 != ',') return false;
  std::string rest;
  if (in >> rest) return false;
  v = glm::vec3(x, y, z);
  return true;
}

// "X,Y,Z:TX,TY,TZ", as C prints a camera.
bool parse_camera(const std::string& v, std::pair<glm::vec3, glm::vec3>& out) {
  const size_t colon = v.find(':');
  glm::vec3 p, t;
  if (colon == std::string::npos || !parse_vec3(v.substr(0, colon), p) || !parse_vec3(v.substr(colon + 1), t)) return false;
  out = {p, t};
  return true;
}

// A --views file: a camera a line; blank lines and lines from # on are skipped.
bool read_views(const fs::path& path, std::vector<std::pair<glm::vec3, glm::vec3>>& views, std::string& message) {
  std::ifstream in(path);
  if (!in) {
    message = path.string() + ": cannot read the views";
    return false;
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    const size_t a = line.find_first_not_of(" \t\r"), b = line.find_last_not_of(" \t\r");
    if (a == std::string::npos) continue;
    std::pair<glm::vec3, glm::vec3> c;
    if (!parse_camera(line.substr(a, b - a + 1), c)) {
      message = path.string() + ":" + std::to_string(n) + ": a view needs X,Y,Z:TX,TY,TZ, not '" + line.substr(a, b - a + 1) + "'";
      return false;
    }
    views.push_back(c);
  }
  if (views.empty()) {
    message = path.string() + ": no views in the file";
    return false;
  }
  return true;
}

}  // namespace

namespace {

// Takes `into` from an option's value as it is (a file name).
auto text(std::filesystem::path& into) {
  return [&into](const std::string& v) {
    into = v;
    return std::string();
  };
}

// An option with a value: "--frames needs a value" when none follows it, `take`'s own message
// when the value is wrong.
void option(cli::Args& args, const std::string& flag, std::function<std::string(const std::string&)> take) {
  args.value(flag, flag + " needs a value", std::move(take));
}

// What is drawn and written: --headless, --size, --frames, --screenshot, --capture, --stats.
void frame_options(cli::Args& args, ViewerSettings& s) {
  args.flag("--headless", [&] { s.headless = true; });
  option(args, "--size", [&](const std::string& v) {
    int w = 0, h = 0;
    char x = 0;
    std::istringstream in(v);
    if (!(in >> w >> x >> h) || x != 'x' || w < 16 || h < 16 || w > 8192 || h > 8192)
      return std::string("--size needs WxH between 16 and 8192");
    s.width = w;
    s.height = h;
    return std::string();
  });
  option(args, "--frames", [&](const std::string& v) {
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end || n < 1) return std::string("--frames needs a positive number");
    s.frames = int(n);
    return std::string();
  });
  option(args, "--screenshot", text(s.screenshot));
  option(args, "--capture", text(s.capture_dir));
  option(args, "--stats", text(s.stats));
}

// Where the camera is, when, and what it is told: --camera, --views, --time, --fixed-dt,
// --seed, --press, --hold.
void scripted_options(cli::Args& args, ViewerSettings& s) {
  option(args, "--camera", [&](const std::string& v) {
    std::pair<glm::vec3, glm::vec3> c;
    if (!parse_camera(v, c)) return std::string("--camera needs X,Y,Z:TX,TY,TZ");
    s.camera = c;
    return std::string();
  });
  option(args, "--views", [&](const std::string& v) {
    std::string why;
    return read_views(v, s.views, why) ? std::string() : why;
  });
  for (const char* name : {"--time", "--fixed-dt"}) {
    const std::string flag = name;
    option(args, flag, [&s, flag](const std::string& v) {
      char* end = nullptr;
      const float f = std::strtof(v.c_str(), &end);
      if (v.empty() || *end || !(f >= 0) || (flag == "--fixed-dt" && !(f > 0 && f < 10)))
        return flag + " needs a number of seconds";
      if (flag == "--time") s.start_time = f;
      else s.fixed_dt = f;
      return std::string();
    });
  }
  option(args, "--seed", [&](const std::string& v) {
    s.seed = uint32_t(std::strtoul(v.c_str(), nullptr, 10));
    return std::string();
  });
  for (const char* name : {"--press", "--hold"}) {
    const std::string flag = name;
    std::vector<Key>& keys = flag == "--press" ? s.presses : s.held;
    option(args, flag, [flag, &keys](const std::string& v) {
      std::istringstream in(v);
      std::string k;
      while (in >> k) {
        const Key key = key_from_name(k);
        if (key == Key::Unknown) return flag + ": unknown key '" + k + "'";
        keys.push_back(key);
      }
      return std::string();
    });
  }
}

// How the GL draws: --vsync, --msaa, --shadow-size, --reflections, --lamp-shadows, --smoke,
// --thinning; and the wind it shows (--wind).
void rendering_options(cli::Args& args, ViewerSettings& s) {
  auto on_off = [](const std::string& flag, bool& into) {
    return [flag, &into](const std::string& v) {
      if (v != "on" && v != "off") return flag + " needs on or off";
      into = v == "on";
      return std::string();
    };
  };
  option(args, "--vsync", on_off("--vsync", s.vsync));
  option(args, "--reflections", on_off("--reflections", s.reflections));
  option(args, "--lamp-shadows", on_off("--lamp-shadows", s.lamp_shadows));
  option(args, "--smoke", on_off("--smoke", s.smoke));
  option(args, "--thinning", on_off("--thinning", s.thinning));
  option(args, "--msaa", [&](const std::string& v) {
    if (v == "auto") s.msaa = 0;
    else if (v == "1" || v == "2" || v == "4" || v == "8") s.msaa = std::stoi(v);
    else return std::string("--msaa needs 1, 2, 4, 8 or auto");
    return std::string();
  });
  option(args, "--shadow-size", [&](const std::string& v) {
    if (v == "auto") {
      s.shadow_size = -1;
      return std::string();
    }
    char* end = nullptr;
    const long n = std::strtol(v.c_str(), &end, 10);
    if (*end || v.empty() || !(n == 0 || (n >= 64 && n <= 8192)))
      return std::string("--shadow-size needs 0 (no shadows), auto, or a size from 64 to 8192");
    s.shadow_size = int(n);
    return std::string();
  });
  option(args, "--wind", [&](const std::string& v) {
    char* end = nullptr;
    const float f = std::strtof(v.c_str(), &end);
    if (v.empty() || *end || !(f >= 0.0f && f <= kMaxWind)) return std::string("--wind needs a number from 0 (calm) to 2");
    s.wind = f;
    return std::string();
  });
}

}  // namespace

bool parse_arguments(int argc, char** argv, ViewerSettings& s, std::string& message, bool& exit_now) {
  exit_now = false;
  cli::Args args("meadow-view");
  frame_options(args, s);
  scripted_options(args, s);
  rendering_options(args, s);
  bool scene_given = false;
  args.positionals([&](const std::string& v) {
    if (scene_given) return std::string("more than one scene");
    s.scene = v;
    scene_given = true;
    return std::string();
  });
  message = args.parse(argc, argv);
  if (args.help()) {
    message = std::string(kUsageText) + "\n" + kHelpText;
    exit_now = true;
    return true;
  }
  if (args.version()) {
    message = std::string("meadow-view ") + MEADOW_VERSION + " (pack format " + std::to_string(pack::kFormatVersion) + ")\n";
    exit_now = true;
    return true;
  }
  return message.empty();
}

}  // namespace meadow::view
