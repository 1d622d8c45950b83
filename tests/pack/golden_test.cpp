// Pins the format: the sample pack must serialize to the committed bytes, and the committed
// bytes must read back with known values. A deliberate format change regenerates the fixture
// with MEADOW_UPDATE_GOLDEN=1 and bumps kFormatVersion.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "meadow/pack/reader.h"
#include "sample_pack.h"

using namespace meadow::pack;
using namespace meadow::test;

namespace {
const char* kFixture = MEADOW_FIXTURE_DIR "/sample_v5.mpk";

std::vector<uint8_t> slurp(const char* p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) ADD_FAILURE() << "cannot read " << p;
  return {std::istreambuf_iterator<char>(f), {}};
}
}  // namespace

TEST(PackGolden, SamplePackSerializesToTheCommittedBytes) {
  const auto bytes = make_sample_pack();
  if (std::getenv("MEADOW_UPDATE_GOLDEN")) {
    std::ofstream(kFixture, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    GTEST_SKIP() << "rewrote " << kFixture;
  }
  const auto golden = slurp(kFixture);
  ASSERT_FALSE(golden.empty()) << "missing fixture " << kFixture;
  ASSERT_EQ(bytes.size(), golden.size());
  for (size_t i = 0; i < bytes.size(); ++i)
    ASSERT_EQ(bytes[i], golden[i]) << "first difference at byte " << i;
}

TEST(PackGolden, CommittedFixtureReadsBackWithKnownLayout) {
  auto r = Pack::from_bytes(slurp(kFixture));
  ASSERT_TRUE(r.ok()) << r.error().describe();
  const FileHeader& h = r->header();
  EXPECT_EQ(std::string(h.magic, 8), "MEADOWPK");
  EXPECT_EQ(h.version, 5u);
  EXPECT_EQ(h.kind, uint16_t(PackKind::Model));
  EXPECT_EQ(h.toc_offset, 64u);
  EXPECT_EQ(h.toc_count, 35u);
  EXPECT_EQ(h.optional_flags, uint32_t(kOptionalCompressed));
  const ChunkEntry& first = r->chunks()[0];
  EXPECT_EQ(first.kind, fourcc('V', 'L', 'A', 'Y'));
  EXPECT_EQ(first.offset, 64u + 35u * 64u);
  EXPECT_EQ(r->chunks().back().kind, fourcc('S', 'T', 'R', 'S'));
  EXPECT_EQ(r->chunks()[kSampleIndices].codec, uint16_t(Codec::MeshoptIndex));
  EXPECT_EQ(r->chunks()[kSampleCameraBounds].kind, fourcc('C', 'A', 'M', 'B'));
  EXPECT_EQ(r->chunks()[kSampleGroundGrid].kind, fourcc('G', 'R', 'N', 'D'));
  EXPECT_EQ(r->chunks()[kSampleGroundHeights].kind, fourcc('G', 'H', 'G', 'T'));
  ASSERT_EQ(r->ground_heights().size(), 12u);
  EXPECT_EQ(r->ground_heights()[11], kNoGround);
  const auto lights = r->table<Light>();
  ASSERT_EQ(lights.size(), 5u);
  EXPECT_EQ(lights[2].flags, 0u) << "the barn lamp";
  EXPECT_EQ(lights[3].flags, kLightNightOnly) << "a street lamp (version 4)";
}
