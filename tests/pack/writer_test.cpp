#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <filesystem>
#include <fstream>

#include "meadow/pack/reader.h"
#include "meadow/pack/writer.h"
#include "sample_pack.h"

namespace fs = std::filesystem;
using namespace meadow::pack;
using namespace meadow::test;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::path(::testing::TempDir()) / ("meadow_writer_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A file that cannot be read is a failure (two missing files would compare equal).
std::vector<uint8_t> slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) ADD_FAILURE() << "cannot read " << p;
  return {std::istreambuf_iterator<char>(f), {}};
}

size_t entries_in(const fs::path& d) {
  return size_t(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

// A grid's vertices as a raw Vertices chunk of `b`; its index.
uint32_t add_grid_vertices(PackBuilder& b, const SampleGeometry& g) {
  auto v = b.add_vertices({reinterpret_cast<const uint8_t*>(g.vertices.data()), g.vertices.size() * sizeof(SampleVertex)},
                          sizeof(SampleVertex), 0, Codec::Raw);
  EXPECT_TRUE(v.ok());
  return v.ok() ? *v : 0;
}

}  // namespace

TEST(PackWriter, TwoSerializationsOfTheSameContentAreByteIdentical) {
  EXPECT_EQ(make_sample_pack(), make_sample_pack());
}

TEST(PackWriter, TwoWritesOfTheSameContentGiveIdenticalFiles) {
  fs::path d = fresh_dir("identical");
  ASSERT_TRUE(write_pack(make_sample_builder(), d / "a.mpk"));
  ASSERT_TRUE(write_pack(make_sample_builder(), d / "b.mpk"));
  EXPECT_EQ(slurp(d / "a.mpk"), slurp(d / "b.mpk"));
}

TEST(PackWriter, AnUnsyncedWriteGivesTheSameFileAndLeavesNoTemporary) {
  fs::path d = fresh_dir("unsynced");
  const auto bytes = make_sample_pack();
  ASSERT_TRUE(write_file_atomic(d / "a.mpk", bytes));
  ASSERT_TRUE(write_file_atomic(d / "b.mpk", bytes, {.sync = false}));
  ASSERT_TRUE(write_file_atomic(d / "b.mpk", bytes, {.sync = false}));  // over the old one
  EXPECT_EQ(slurp(d / "a.mpk"), slurp(d / "b.mpk"));
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 2u);
}

TEST(PackWriter, PayloadsAreAlignedAndPaddingIsZero) {
  PackBuilder b(PackKind::Static);
  std::vector<uint8_t> big(100000, 7);  // large enough for the 4 KiB rule
  b.add_chunk(fourcc('X', 'T', 'R', 'A'), Codec::Raw, 0, {1, 2, 3}, 3, 3, 1, 0, 0);
  b.add_chunk(fourcc('X', 'T', 'R', 'B'), Codec::Raw, 0, big, big.size(), big.size(), 1, 0, 0);
  auto bytes = b.serialize();
  auto small = entry(bytes, 0), large = entry(bytes, 1);
  EXPECT_EQ(small.offset % kPayloadAlignment, 0u);
  EXPECT_EQ(large.offset % kLargePayloadAlignment, 0u);
  for (uint64_t i = small.offset + small.stored_size; i < large.offset; ++i)
    ASSERT_EQ(bytes[i], 0) << "padding byte at " << i;
  EXPECT_EQ(bytes.size(), large.offset + large.stored_size);
  EXPECT_TRUE(Pack::from_bytes(bytes).ok());
}

TEST(PackWriter, InternsEachStringOnce) {
  PackBuilder b(PackKind::Scene);
  StringRef a = b.add_string("lamp"), c = b.add_string("campfire"), a2 = b.add_string("lamp");
  EXPECT_EQ(a.offset, a2.offset);
  EXPECT_NE(a.offset, c.offset);
  EXPECT_EQ(b.add_string("").offset, 0u);
}

TEST(PackWriter, RejectsIndicesAtOrAboveTheVertexCount) {
  PackBuilder b(PackKind::Model);
  SampleGeometry g = make_grid(2);
  const uint32_t v = add_grid_vertices(b, g);
  const uint32_t bad[] = {0, 1, 4};
  auto r = b.add_indices(bad, 2, v, Codec::Raw);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidArgument);
}

TEST(PackWriter, IndicesEncodedApartMakeTheSameChunkAsAddIndices) {
  SampleGeometry g = make_grid(8);
  const std::span<const uint8_t> bytes{reinterpret_cast<const uint8_t*>(g.vertices.data()),
                                       g.vertices.size() * sizeof(SampleVertex)};
  for (Codec codec : {Codec::Raw, Codec::MeshoptIndex}) {
    PackBuilder direct(PackKind::Model), apart(PackKind::Model);
    const uint32_t v1 = direct.add_vertices(bytes, sizeof(SampleVertex), 0, Codec::Raw).value();
    const uint32_t v2 = apart.add_vertices(bytes, sizeof(SampleVertex), 0, Codec::Raw).value();
    ASSERT_TRUE(direct.add_indices(g.indices, 2, v1, codec).ok());
    auto encoded = encode_indices(g.indices, 2, g.vertices.size(), codec);
    ASSERT_TRUE(encoded.ok());
    ASSERT_TRUE(apart.add_indices(std::move(*encoded), v2).ok());
    EXPECT_EQ(direct.serialize(), apart.serialize());
  }
}

TEST(PackWriter, IndicesEncodedForAnotherVertexCountAreRefused) {
  PackBuilder b(PackKind::Model);
  SampleGeometry g = make_grid(2);
  const uint32_t v = add_grid_vertices(b, g);
  auto encoded = encode_indices(g.indices, 2, g.vertices.size() + 1, Codec::Raw);
  ASSERT_TRUE(encoded.ok());
  auto r = b.add_indices(std::move(*encoded), v);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidArgument);
  const uint32_t beyond[] = {0, 1, uint32_t(g.vertices.size())};
  EXPECT_FALSE(encode_indices(beyond, 2, g.vertices.size(), Codec::MeshoptIndex).ok());
}

TEST(PackWriter, RejectsAVertexStrideTheMeshoptCodecCannotTake) {
  PackBuilder b(PackKind::Model);
  std::vector<uint8_t> v(18 * 3);
  auto r = b.add_vertices(v, 18, 0, Codec::MeshoptVertex);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidArgument);
}

TEST(PackWriter, FailedWriteLeavesThePreviousFileWholeAndNoTemporary) {
  fs::path d = fresh_dir("failed");
  fs::path p = d / "static.mpk";
  PackBuilder small(PackKind::Static);
  small.add_chunk(fourcc('X', 'T', 'R', 'A'), Codec::Raw, 0, {1, 2, 3}, 3, 3, 1, 0, 0);
  ASSERT_TRUE(write_pack(small, p));
  const auto before = slurp(p);

  PackBuilder large(PackKind::Static);
  std::vector<uint8_t> big(1 << 20, 9);
  large.add_chunk(fourcc('X', 'T', 'R', 'A'), Codec::Raw, 0, big, big.size(), big.size(), 1, 0, 0);

  // A real write failure: the process may not grow any file past 64 KiB (EFBIG).
  struct rlimit old {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto old_handler = signal(SIGXFSZ, SIG_IGN);
  struct rlimit lim = old;
  lim.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &lim), 0);
  Status s = write_pack(large, p);
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, old_handler);

  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::Io);
  EXPECT_NE(s.error().message.find("static.mpk"), std::string::npos) << s.error().message;
  EXPECT_EQ(slurp(p), before);
  EXPECT_EQ(entries_in(d), 1u) << "a temporary file was left behind";
}

namespace {
std::vector<std::string> g_told;  // what on_temporary was told, null as ""
void tell(const char* path) { g_told.push_back(path ? path : ""); }
}  // namespace

// The viewer's watchdog removes a temporary file whose writer it ends: the writer names it while
// it exists, and says when it is gone, renamed or removed.
TEST(PackWriter, TheTemporaryFileIsNamedWhileItExists) {
  fs::path d = fresh_dir("told");
  const std::vector<uint8_t> bytes = {1, 2, 3};
  g_told.clear();
  ASSERT_TRUE(write_file_atomic(d / "shot.png", bytes, {.sync = false, .on_temporary = tell}));
  ASSERT_EQ(g_told.size(), 2u);
  EXPECT_EQ(fs::path(g_told[0]).parent_path(), d);
  EXPECT_EQ(fs::path(g_told[0]).filename().string().rfind(".shot.png.tmp-", 0), 0u) << g_told[0];
  EXPECT_EQ(g_told[1], "");
  EXPECT_FALSE(fs::exists(g_told[0]));
  EXPECT_EQ(slurp(d / "shot.png"), bytes);

  fs::create_directory(d / "dir.png");  // renaming onto a folder fails: the temporary is removed
  g_told.clear();
  EXPECT_FALSE(write_file_atomic(d / "dir.png", bytes, {.sync = false, .on_temporary = tell}).ok());
  ASSERT_EQ(g_told.size(), 2u);
  EXPECT_EQ(g_told[1], "");
  EXPECT_FALSE(fs::exists(g_told[0]));
}

TEST(PackWriter, WriteOverADirectoryFailsAndRemovesItsTemporary) {
  fs::path d = fresh_dir("over_dir");
  fs::create_directory(d / "trees.mpk");
  Status s = write_pack(make_sample_builder(), d / "trees.mpk");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::Io);
  EXPECT_TRUE(fs::is_directory(d / "trees.mpk"));
  EXPECT_EQ(entries_in(d), 1u);
}

TEST(PackWriter, WriteIntoAMissingFolderNamesThePath) {
  fs::path p = fresh_dir("missing") / "no" / "such" / "scene.mpk";
  Status s = write_pack(make_sample_builder(), p);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::Io);
  EXPECT_NE(s.error().message.find(p.string()), std::string::npos) << s.error().message;
}

// The file names of a cooked folder come from one table: every kind has one, and it reads back.
TEST(PackKinds, EachKindHasOneFileNameThatReadsBack) {
  for (uint16_t k = meadow::pack::kPackKindMin; k <= meadow::pack::kPackKindMax; ++k) {
    const auto kind = meadow::pack::PackKind(k);
    const std::string file = meadow::pack::pack_file_name(kind);
    EXPECT_EQ(file, std::string(meadow::pack::pack_kind_name(k)) + ".mpk");
    EXPECT_EQ(meadow::pack::pack_kind_of_file(file), kind) << file;
    EXPECT_EQ(meadow::pack::pack_kind_of_file(meadow::pack::pack_kind_name(k)), kind) << file;
  }
  EXPECT_EQ(meadow::pack::pack_file_name(meadow::pack::PackKind::Trees), "trees.mpk");
  EXPECT_EQ(meadow::pack::pack_file_name(meadow::pack::PackKind(99)), "");
  EXPECT_FALSE(meadow::pack::pack_kind_of_file("forest.mpk"));
  EXPECT_FALSE(meadow::pack::pack_kind_of_file("Static.mpk"));
  EXPECT_FALSE(meadow::pack::pack_kind_of_file(""));
}
