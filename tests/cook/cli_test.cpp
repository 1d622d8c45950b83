// meadow-cook as a user runs it: exit codes and messages; and the assimp-testmodels corpus.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <sstream>

#include "cook_fixture.h"

using namespace meadow::test;

namespace {

struct Ran {
  int rc;
  bool crashed;
  std::string err;
};

Ran run_cook(const std::string& args) {
  const fs::path d = test_dir();
  fs::create_directories(d);
  const fs::path err = d / "stderr";
  const std::string cmd = "timeout 120 " + std::string(MEADOW_COOK_EXE) + " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  std::ifstream f(err);
  std::stringstream s;
  s << f.rdbuf();
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  // timeout(1) reports a killed child as 124, or 128+signal; a shell reports 128+signal.
  return {rc, !WIFEXITED(status) || rc >= 124, s.str()};
}

// Single-quoted for the shell (appended piecewise: GCC 12 warns falsely on "'" + string).
std::string quoted(const std::string& s) {
  std::string q(1, '\'');
  q += s;
  q += '\'';
  return q;
}

}  // namespace

TEST(MeadowCookCli, ExitCodes) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  fs::create_directories(d);
  EXPECT_EQ(run_cook("").rc, 2);
  EXPECT_EQ(run_cook("--bogus").rc, 2);
  EXPECT_EQ(run_cook((d / "x.obj").string()).rc, 2) << "no -o";
  Ran only_bad = run_cook((d / "scene.json").string() + " -o " + (d / "out").string() + " --only sky");
  EXPECT_EQ(only_bad.rc, 2);
  EXPECT_NE(only_bad.err.find("--only needs one of static, trees, balloon, scene"), std::string::npos) << only_bad.err;
  Ran only_model = run_cook((d / "x.obj").string() + " -o " + (d / "out").string() + " --only static");
  EXPECT_EQ(only_model.rc, 2);
  EXPECT_NE(only_model.err.find("not of a model"), std::string::npos) << only_model.err;
  EXPECT_EQ(run_cook("--help").rc, 0);
  EXPECT_EQ(run_cook("--version").rc, 0);
  Ran missing = run_cook((d / "missing.obj").string() + " -o " + (d / "out").string());
  EXPECT_EQ(missing.rc, 1);
  EXPECT_NE(missing.err.find("missing.obj: error: no such file"), std::string::npos) << missing.err;
  write_text(d / "bad.obj", "v 0 0 0\nf 1 1 7\n");
  Ran bad = run_cook((d / "bad.obj").string() + " -o " + (d / "out").string());
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("bad.obj:2: error:"), std::string::npos) << bad.err;
  write_text(d / "ok.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(d / "file", "x");
  EXPECT_EQ(run_cook((d / "ok.obj").string() + " -o " + (d / "file").string()).rc, 3);
  Ran ok = run_cook((d / "ok.obj").string() + " -o " + (d / "out").string() + " --report " + (d / "r.json").string());
  EXPECT_EQ(ok.rc, 0) << ok.err;
  EXPECT_NE(ok.err.find("cooked      model.mpk"), std::string::npos) << ok.err;
  std::ifstream rep(d / "r.json");
  auto j = nlohmann::json::parse(rep);
  EXPECT_EQ(j["packs"][0]["file"], "model.mpk");
  EXPECT_EQ(j["packs"][0]["triangles"], 1);
  EXPECT_TRUE(j["packs"][0].contains("acmr"));
  Ran dep = run_cook((d / "ok.obj").string() + " -o " + (d / "out").string() + " --depfile " + (d / "dep.d").string() +
                     " --stamp " + (d / "stamp").string());
  EXPECT_EQ(dep.rc, 0) << dep.err;
  EXPECT_TRUE(fs::exists(d / "stamp"));
  std::ifstream depfile(d / "dep.d");
  std::string deps((std::istreambuf_iterator<char>(depfile)), {});
  EXPECT_EQ(deps.rfind((d / "stamp").string() + ":", 0), 0u) << deps;
  EXPECT_NE(deps.find((d / "ok.obj").string()), std::string::npos) << "an up-to-date cook still lists its inputs: " << deps;
  Ran quiet = run_cook((d / "ok.obj").string() + " -o " + (d / "out").string() + " -q");
  EXPECT_EQ(quiet.rc, 0);
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
}

// The OBJ importer is a module loaded on the first OBJ: when it is missing or from another
// build, an OBJ cook fails with a message that says which file and why, and a glTF cook, which
// does not need it, goes on.
TEST(MeadowCookCli, TheObjImporterModuleIsCheckedBeforeUse) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  fs::create_directories(d);
  write_text(d / "ok.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string env_missing = "MEADOW_OBJ_IMPORTER=" + (d / "nowhere.so").string() + " ";
  auto cook_with = [&](const std::string& env, const fs::path& model) {
    const std::string cmd = env + "timeout 120 " + std::string(MEADOW_COOK_EXE) + " --force " + model.string() +
                            " -o " + (d / "out").string() + " >/dev/null 2>" + (d / "err").string();
    const int status = std::system(cmd.c_str());
    std::ifstream f(d / "err");
    std::stringstream s;
    s << f.rdbuf();
    return std::pair{WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
  };
  auto [rc1, err1] = cook_with(env_missing, d / "ok.obj");
  EXPECT_EQ(rc1, 1);
  EXPECT_NE(err1.find("ok.obj: error: cannot find the OBJ importer"), std::string::npos) << err1;
  EXPECT_NE(err1.find("nowhere.so"), std::string::npos) << err1;
  // A shared library that is not the importer (zlib's) is refused by name.
  const std::string env_other = "MEADOW_OBJ_IMPORTER=/lib/x86_64-linux-gnu/libz.so.1 ";
  auto [rc2, err2] = cook_with(env_other, d / "ok.obj");
  EXPECT_EQ(rc2, 1);
  EXPECT_NE(err2.find("is from another build of Meadow"), std::string::npos) << err2;
  // glTF needs no module.
  const fs::path glb = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  ASSERT_TRUE(fs::exists(glb)) << "assimp-testmodels is a test dependency";
  auto [rc3, err3] = cook_with(env_missing, glb);
  EXPECT_EQ(rc3, 0) << err3;
}

// Every OBJ and glTF 2.0 model Debian ships in assimp-testmodels either cooks to packs that
// validate or fails with a clear error. None crashes or hangs.
TEST(AssimpTestModels, EachCooksOrFailsCleanly) {
  const fs::path root = "/usr/share/assimp/models";
  ASSERT_TRUE(fs::is_directory(root)) << "assimp-testmodels is a test dependency (scripts/setup.sh)";
  std::vector<fs::path> models;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    const std::string rel = e.path().lexically_relative(root).string();
    if (rel.rfind("OBJ/", 0) == 0 && ext == ".obj") models.push_back(e.path());
    if (rel.rfind("glTF2/", 0) == 0 && (ext == ".gltf" || ext == ".glb")) models.push_back(e.path());
    if (rel.rfind("invalid/", 0) == 0 && ext == ".obj") models.push_back(e.path());
  }
  std::sort(models.begin(), models.end());
  ASSERT_GT(models.size(), 40u);
  int cooked = 0, refused = 0;
  const fs::path out = test_dir() / "out";
  for (const fs::path& m : models) {
    fs::remove_all(out);
    Ran r = run_cook(quoted(m.string()) + " -o " + out.string() + " -q");
    ASSERT_FALSE(r.crashed) << m << " crashed or hung: " << r.err;
    if (r.rc == 0) {
      ++cooked;
      const std::string v = quoted(MEADOW_PACK_EXE) + " validate -q " + (out / "model.mpk").string() +
                            " " + (out / "scene.mpk").string();
      EXPECT_EQ(std::system(v.c_str()), 0) << m << " cooked to packs that do not validate";
    } else {
      ++refused;
      EXPECT_EQ(r.rc, 1) << m;
      EXPECT_NE(r.err.find(": error: "), std::string::npos) << m << " failed without an error line: " << r.err;
    }
  }
  std::printf("assimp-testmodels: %d cooked, %d refused with an error\n", cooked, refused);
  EXPECT_GT(cooked, refused);
}

// A model whose file name is not UTF-8 (Linux allows any bytes) cooks, reports and is
// inspected like any other: the JSON the cooker and meadow-pack write shows such bytes as
// U+FFFD instead of stopping.
TEST(MeadowCookCli, AFileNameThatIsNotUtf8CooksReportsAndInspects) {
  const fs::path d = test_dir();
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path glb = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  ASSERT_TRUE(fs::exists(glb)) << "assimp-testmodels is a test dependency";
  const fs::path model = d / "box\x90.glb";
  fs::copy_file(glb, model);
  auto run = [&](const std::string& cmd) {
    const int status = std::system(("timeout 120 " + cmd + " >" + (d / "out.txt").string() + " 2>&1").c_str());
    std::ifstream f(d / "out.txt");
    std::stringstream s;
    s << f.rdbuf();
    return std::pair{WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
  };
  const std::string out = (d / "out").string();
  auto [rc, text] = run(std::string(MEADOW_COOK_EXE) + " '" + model.string() + "' -o " + out + " --report " +
                        (d / "report.json").string());
  EXPECT_EQ(rc, 0) << text;
  std::ifstream report(d / "report.json");
  std::stringstream r;
  r << report.rdbuf();
  EXPECT_NE(r.str().find("box\xef\xbf\xbd.glb"), std::string::npos) << r.str();
  auto [again, again_text] = run(std::string(MEADOW_COOK_EXE) + " '" + model.string() + "' -o " + out);
  EXPECT_EQ(again, 0) << again_text;
  // A texture named by its image file carries the bytes into the pack.
  fs::copy_file("/usr/share/assimp/models/glTF2/BoxTextured-glTF/CesiumLogoFlat.png", d / "logo\x90.png");
  write_text(d / "quad.mtl", "newmtl Logo\nmap_Kd logo\x90.png\n");
  write_text(d / "quad.obj", "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl Logo\nf 1/1 2/2 3/3\n");
  auto [quad, quad_text] = run(std::string(MEADOW_COOK_EXE) + " " + (d / "quad.obj").string() + " -o " + out + "2");
  EXPECT_EQ(quad, 0) << quad_text;
  auto [info, info_text] = run(std::string(MEADOW_PACK_EXE) + " info --json " + out + "2/model.mpk");
  EXPECT_EQ(info, 0) << info_text;
  EXPECT_NE(info_text.find("logo\xef\xbf\xbd.png"), std::string::npos) << info_text;
}
