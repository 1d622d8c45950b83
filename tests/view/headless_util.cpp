#include "headless_util.h"

#include <gtest/gtest.h>
#include <stb_image.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

namespace meadow::test {

glm::vec3 Image::mean(float x0, float y0, float x1, float y1) const {
    glm::vec3 s(0);
    int n = 0;
    for (int y = int(y0 * h); y < int(y1 * h); ++y)
      for (int x = int(x0 * w); x < int(x1 * w); ++x) {
        s += glm::vec3(at(x, y));
        ++n;
      }
    return n ? s / float(n) : s;
}

Image load_png(const fs::path& p) {
  Image img;
  int comp = 0;
  stbi_uc* d = stbi_load(p.c_str(), &img.w, &img.h, &comp, 4);
  if (d) {
    img.px.assign(d, d + size_t(img.w) * img.h * 4);
    stbi_image_free(d);
  }
  return img;
}

double mean_abs_diff(const Image& a, const Image& b) {
  if (a.px.size() != b.px.size() || a.px.empty()) return 1e9;
  double s = 0;
  for (size_t i = 0; i < a.px.size(); ++i) s += std::abs(int(a.px[i]) - int(b.px[i]));
  return s / double(a.px.size());
}


Ran view(const std::string& args) {
  const fs::path d = test_dir();
  fs::create_directories(d);
  // Under the asan preset, Mesa's EGL and llvmpipe leave a few small allocations at exit that
  // LeakSanitizer reports without a usable stack (the driver has no frame pointers): leaks are
  // not checked in the viewer's process; ASan's other checks stay on.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string env = std::string("ASAN_OPTIONS='") + (asan ? asan : "") + ":detect_leaks=0' ";
  const std::string cmd = env + "timeout 300 " + std::string(MEADOW_VIEW_EXE) + " " + args + " >" + (d / "out").string() +
                          " 2>" + (d / "err").string();
  const int status = std::system(cmd.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(d / "out"), slurp(d / "err")};
}

const fs::path& cooked_scene() {
  static const fs::path out = [] {
    const fs::path root = test_dir() / "scene";
    fs::remove_all(root);
    const fs::path scene = write_small_scene(root / "src", 24, true);
    auto r = cook_dir(scene, root / "packs");
    EXPECT_EQ(r.status, meadow::cook::CookResult::Status::Ok) << diags_text(r);
    return root / "packs";
  }();
  return out;
}


Image shot_after(const std::string& press, const fs::path& png, const std::string& extra) {
  Ran r = view(cooked_scene().string() + " --headless --frames 2" + kSize + kCamera + extra + " --press \"" + press +
               "\" --screenshot " + png.string());
  EXPECT_EQ(r.rc, 0) << r.err;
  return load_png(png);
}

}  // namespace meadow::test
