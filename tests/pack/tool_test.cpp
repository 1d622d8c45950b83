// meadow-pack, run as a user runs it: exit codes, stdout and stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "meadow/pack/writer.h"
#include "sample_pack.h"

namespace fs = std::filesystem;
using namespace meadow::pack;
using namespace meadow::test;

namespace {

struct ToolRun {
  int rc;
  std::string out, err;
};

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// ctest runs tests in parallel processes: every file a test touches is named after the test.
fs::path test_dir() {
  return fs::path(::testing::TempDir()) /
         (std::string("meadow_pack_tool_") +
          ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

ToolRun run(const std::string& args) {
  fs::path out = test_dir() / "stdout", err = test_dir() / "stderr";
  std::string cmd = std::string(MEADOW_PACK_EXE) + " " + args + " >" + out.string() + " 2>" +
                    err.string();
  int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

class MeadowPackTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_dir();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    good_ = (dir_ / "good.mpk").string();
    ASSERT_TRUE(write_pack(make_sample_builder(), good_));
  }
  std::string write_bytes(const std::string& name, const std::vector<uint8_t>& b) {
    std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
    return p;
  }
  fs::path dir_;
  std::string good_;
};

}  // namespace

TEST_F(MeadowPackTool, ValidateAcceptsAGoodPack) {
  ToolRun r = run("validate " + good_);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("ok"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

TEST_F(MeadowPackTool, ValidateReportsATruncatedPackWithExit1) {
  auto b = make_sample_pack();
  b.resize(b.size() - 100);
  std::string bad = write_bytes("truncated.mpk", b);
  ToolRun r = run("validate " + good_ + " " + bad);
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(r.err.rfind(bad + ": error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("offset"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line per bad pack";
}

TEST_F(MeadowPackTool, ValidateNamesTheChunkOfAFlippedByte) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleMaterials);
  b[e.offset + 3] ^= 0xFF;
  std::string bad = write_bytes("flipped.mpk", b);
  ToolRun r = run("validate " + bad);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(chunk " + std::to_string(kSampleMaterials) + ", offset "),
            std::string::npos)
      << r.err;
}

TEST_F(MeadowPackTool, ValidateReportsAMissingFile) {
  ToolRun r = run("validate " + (dir_ / "absent.mpk").string());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("absent.mpk: error: cannot open"), std::string::npos) << r.err;
}

TEST_F(MeadowPackTool, UsageErrorsExitWith2) {
  EXPECT_EQ(run("").rc, 2);
  EXPECT_EQ(run("validate").rc, 2);
  EXPECT_EQ(run("frobnicate x").rc, 2);
  EXPECT_EQ(run("info").rc, 2);
  EXPECT_EQ(run("info --bogus " + good_).rc, 2);
  EXPECT_EQ(run("diff " + good_).rc, 2);
}

TEST_F(MeadowPackTool, HelpAndVersionExit0) {
  ToolRun h = run("--help");
  EXPECT_EQ(h.rc, 0);
  EXPECT_NE(h.out.find("validate"), std::string::npos);
  ToolRun v = run("--version");
  EXPECT_EQ(v.rc, 0);
  EXPECT_NE(v.out.find("pack format " + std::to_string(meadow::pack::kFormatVersion)), std::string::npos);
}

TEST_F(MeadowPackTool, InfoJsonDescribesThePack) {
  ToolRun r = run("info --json " + good_);
  ASSERT_EQ(r.rc, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "model");
  EXPECT_EQ(j["version"], meadow::pack::kFormatVersion);
  ASSERT_EQ(j["textures"].size(), 2u);
  EXPECT_EQ(j["textures"][0]["format"], "BC3");
  EXPECT_EQ(j["textures"][1]["faces"], 6);
  EXPECT_EQ(j["chunks"].size(), 35u);
  EXPECT_EQ(j["chunks"][kSampleGroundHeights]["kind"], "GroundHeights");
  EXPECT_EQ(j["camera_bounds"]["max"], nlohmann::json({48.0, 95.0, 48.0}));
  EXPECT_EQ(j["camera_bounds"]["clearance"], 1.5);
  EXPECT_EQ(j["ground"]["columns"], 4);
  EXPECT_EQ(j["ground"]["rows"], 3);
  EXPECT_EQ(j["ground"]["samples_with_ground"], 11);
  EXPECT_EQ(j["chunks"][kSampleVertices]["kind"], "Vertices");
  EXPECT_EQ(j["chunks"][kSampleVertices]["codec"], "meshopt-vertex");
  EXPECT_EQ(j["totals"]["vertices"], 36);
  EXPECT_EQ(j["totals"]["triangles"], 52);
  EXPECT_EQ(j["totals"]["batches"], 2);
  EXPECT_EQ(j["totals"]["instances"], 3);
  EXPECT_EQ(j["totals"]["textures"], 2);
  EXPECT_EQ(j["totals"]["lights"], 5);
  EXPECT_EQ(j["totals"]["tour_points"], 10);
}

TEST_F(MeadowPackTool, InfoTextListsChunksAndTotals) {
  ToolRun r = run("info " + good_);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("model pack"), std::string::npos);
  EXPECT_NE(r.out.find("TextureData"), std::string::npos);
  EXPECT_NE(r.out.find("36 vertices, 52 triangles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CameraBounds"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("camera: within [-48, -5, -48] .. [48, 95, 48] (ceiling 95 m), 1.5 m above the ground"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("ground: 4x3 samples every 4 m from x -6, z -4; heights 0.5 .. 2 m; 11 of 12 samples on ground"),
            std::string::npos)
      << r.out;
}

TEST_F(MeadowPackTool, DiffOfIdenticalPacksExits0) {
  std::string copy = write_bytes("copy.mpk", make_sample_pack());
  ToolRun r = run("diff " + good_ + " " + copy);
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("0 changed, 0 added, 0 removed"), std::string::npos) << r.out;
}

TEST_F(MeadowPackTool, DiffListsChangedAndAddedChunks) {
  PackBuilder b = make_sample_builder();
  b.add_chunk(fourcc('F', 'U', 'T', 'R'), Codec::Raw, 0, {1, 2, 3, 4}, 4, 1, 4, 0, 0);
  std::string other = write_bytes("other.mpk", b.serialize());
  ToolRun r = run("diff " + good_ + " " + other);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("added"), std::string::npos) << r.out;
  // Adding a chunk shifts no content, so only the new one is reported.
  EXPECT_NE(r.out.find("0 changed, 1 added, 0 removed"), std::string::npos) << r.out;

  auto bytes = make_sample_pack();
  ChunkEntry e = entry(bytes, kSampleLights);
  Light l = read_at<Light>(bytes, e.offset);
  l.intensity = 99;
  write_at(bytes, e.offset, l);
  reseal(bytes);
  std::string changed = write_bytes("changed.mpk", bytes);
  ToolRun r2 = run("diff " + good_ + " " + changed);
  EXPECT_EQ(r2.rc, 1);
  EXPECT_NE(r2.out.find("changed  Lights"), std::string::npos) << r2.out;
}

TEST_F(MeadowPackTool, DiffOfAnInvalidPackExits3) {
  auto b = make_sample_pack();
  b[10] ^= 1;
  std::string bad = write_bytes("bad.mpk", b);
  ToolRun r = run("diff " + good_ + " " + bad);
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("bad.mpk: error:"), std::string::npos) << r.err;
}
