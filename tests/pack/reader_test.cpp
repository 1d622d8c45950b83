#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include <cstddef>
#include <random>

#include "meadow/pack/reader.h"
#include "meadow/pack/writer.h"
#include "sample_pack.h"

using namespace meadow::pack;
using namespace meadow::test;

namespace {

Result<Pack> open_bytes(std::vector<uint8_t> bytes) { return Pack::from_bytes(std::move(bytes)); }

// Asserts that `bytes` is refused with `kind`, and returns the error for further checks.
Error expect_rejected(std::vector<uint8_t> bytes, ErrorKind kind) {
  auto r = open_bytes(std::move(bytes));
  EXPECT_FALSE(r.ok()) << "expected " << error_kind_name(kind);
  if (r.ok()) return {};
  EXPECT_EQ(r.error().kind, kind) << "got " << error_kind_name(r.error().kind) << ": "
                                  << r.error().describe();
  return r.error();
}

FileHeader header_of(const std::vector<uint8_t>& b) { return read_at<FileHeader>(b, 0); }

}  // namespace

// ---- Round trip ---------------------------------------------------------------------------

TEST(PackRoundTrip, EveryChunkKindReadsBackAsWritten) {
  auto r = open_bytes(make_sample_pack());
  ASSERT_TRUE(r.ok()) << r.error().describe();
  const Pack& p = *r;
  EXPECT_EQ(p.kind(), PackKind::Model);

  // Geometry decodes to exactly what went in.
  const SampleGeometry g = make_grid(6);
  const ChunkEntry& ve = p.chunks()[kSampleVertices];
  EXPECT_EQ(ve.codec, uint16_t(Codec::MeshoptVertex));
  EXPECT_LT(ve.stored_size, ve.raw_size);
  std::vector<uint8_t> verts(ve.raw_size);
  ASSERT_TRUE(p.decode(kSampleVertices, verts));
  EXPECT_EQ(0, std::memcmp(verts.data(), g.vertices.data(), verts.size()));

  std::vector<uint16_t> idx(g.indices.size());
  ASSERT_TRUE(p.decode(kSampleIndices, {reinterpret_cast<uint8_t*>(idx.data()), idx.size() * 2}));
  for (size_t i = 0; i < idx.size(); ++i) ASSERT_EQ(idx[i], g.indices[i]);
  std::vector<uint32_t> coarse(6);
  ASSERT_TRUE(p.decode(kSampleRawIndices, {reinterpret_cast<uint8_t*>(coarse.data()), 24}));
  EXPECT_EQ(coarse, (std::vector<uint32_t>{0, 30, 5, 5, 30, 35}));

  auto layouts = p.table<VertexLayout>();
  ASSERT_EQ(layouts.size(), 1u);
  EXPECT_EQ(layouts[0].stride, sizeof(SampleVertex));
  EXPECT_EQ(layouts[0].attributes[2].format, uint8_t(AttributeFormat::Unorm16x2));

  auto batches = p.table<Batch>();
  ASSERT_EQ(batches.size(), 2u);
  EXPECT_EQ(batches[1].lod, 1u);
  EXPECT_FLOAT_EQ(batches[1].lod_error, 0.05f);

  auto meshes = p.table<Mesh>();
  ASSERT_EQ(meshes.size(), 1u);
  EXPECT_EQ(p.string(meshes[0].name), "grid");
  EXPECT_EQ(meshes[0].lod_count, 2u);

  auto mats = p.table<Material>();
  ASSERT_EQ(mats.size(), 2u);
  EXPECT_EQ(p.string(mats[0].name), "leaves");
  EXPECT_EQ(mats[0].alpha_mode, uint8_t(AlphaMode::Cutout));
  EXPECT_FLOAT_EQ(mats[0].alpha_cutoff, 0.5f);
  EXPECT_EQ(p.string(mats[1].name), "plaster");

  auto tex = p.table<Texture>();
  ASSERT_EQ(tex.size(), 2u);
  EXPECT_EQ(tex[0].mip_count, 3);
  EXPECT_TRUE(tex[1].flags & kTextureCubemap);
  for (uint32_t mip = 0; mip < 3; ++mip) {
    auto c = p.texture_mip(0, 0, mip);
    ASSERT_TRUE(c);
    auto data = p.stored(*c);
    ASSERT_EQ(data.size(), 16u) << "one BC3 block, however small the mip";
    EXPECT_EQ(p.chunks()[*c].count, 1u);
    EXPECT_EQ(p.chunks()[*c].stride, 16u);
    EXPECT_EQ(data[1], uint8_t(37 + mip * 11));
  }
  for (uint32_t face = 0; face < 6; ++face) {
    auto c = p.texture_mip(1, face, 1);
    ASSERT_TRUE(c) << "face " << face;
    ASSERT_FALSE(p.stored(*c).empty()) << "face " << face;
    EXPECT_EQ(p.stored(*c)[0], uint8_t(40 * face + 1));
  }
  EXPECT_FALSE(p.texture_mip(1, 6, 0));

  auto inst = p.table<Instance>();
  ASSERT_EQ(inst.size(), 3u);
  EXPECT_FLOAT_EQ(inst[2].transform[3], 20.0f);
  EXPECT_FLOAT_EQ(inst[1].params[0], 0.7f);

  auto lights = p.table<Light>();
  ASSERT_EQ(lights.size(), 5u);
  EXPECT_EQ(lights[0].type, uint8_t(LightType::Directional));
  EXPECT_EQ(p.string(lights[3].name), "StreetLampL");

  auto tour = p.table<TourSample>();
  ASSERT_EQ(tour.size(), 10u);
  EXPECT_FLOAT_EQ(tour[0].position[0], 27.0f);

  auto paths = p.table<AnimationPath>();
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(p.string(paths[0].name), "balloon_flight");
  EXPECT_EQ(p.table<PathSample>().size(), 8u);

  ASSERT_NE(p.single<Sky>(), nullptr);
  EXPECT_EQ(p.single<Sky>()->day_cubemap, 1u);
  ASSERT_NE(p.single<SceneSettings>(), nullptr);
  EXPECT_EQ(p.single<SceneSettings>()->rain_drop_count, 4000u);
  auto refs = p.table<PackRef>();
  ASSERT_EQ(refs.size(), 1u);
  EXPECT_EQ(p.string(refs[0].file), "static.mpk");
  EXPECT_EQ(refs[0].content_hash, 0x1234abcdULL);

  const CameraBounds* cam = p.single<CameraBounds>();
  ASSERT_NE(cam, nullptr);
  EXPECT_EQ(cam->flags, kCameraBox);
  EXPECT_FLOAT_EQ(cam->max[1], 95.0f);
  EXPECT_FLOAT_EQ(cam->clearance, 1.5f);
  const GroundGrid* grid = p.single<GroundGrid>();
  ASSERT_NE(grid, nullptr);
  EXPECT_EQ(grid->columns, 4u);
  EXPECT_EQ(grid->rows, 3u);
  const auto heights = p.ground_heights();
  ASSERT_EQ(heights.size(), 12u);
  EXPECT_FLOAT_EQ(heights[5], 1.0f);  // row 1, column 1
  EXPECT_EQ(heights[11], kNoGround);
}

TEST(PackRoundTrip, SummaryCountsWhatThePackHolds) {
  auto r = open_bytes(make_sample_pack());
  ASSERT_TRUE(r.ok());
  PackSummary s = summarize(*r);
  EXPECT_EQ(s.vertices, 36u);
  EXPECT_EQ(s.triangles, 50u + 2u);
  EXPECT_EQ(s.batches, 2u);
  EXPECT_EQ(s.instances, 3u);
  EXPECT_EQ(s.textures, 2u);
  EXPECT_EQ(s.texture_bytes, 3 * 16u + 6 * 2 * 8u);  // BC3 blocks of 3 mips, BC1 of 6 faces x 2
  EXPECT_EQ(s.lights, 5u);
  EXPECT_EQ(s.tour_points, 10u);
}

TEST(PackRoundTrip, OpensFromAFileByMapping) {
  auto path = std::filesystem::path(::testing::TempDir()) / "meadow_reader_map.mpk";
  ASSERT_TRUE(write_pack(make_sample_builder(), path));
  auto r = Pack::open(path);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(r->table<Light>().size(), 5u);
}

namespace {
// A pack with one 1 MiB mip, large enough for whole pages of its own (large payloads start on
// a page), written to `path`.
PackBuilder big_mip_pack(std::vector<uint8_t>& texels) {
  PackBuilder b(PackKind::Model);
  Texture t{b.add_string("big"), 512, 512, 1, 1, uint8_t(TextureFormat::RGBA8), 0, 0};
  b.add_row(t);
  texels.resize(512 * 512 * 4);
  for (size_t i = 0; i < texels.size(); ++i) texels[i] = uint8_t(i * 7);
  b.add_texture_mip(0, 0, 0, texels, 4);
  return b;
}
long resident_pages() {
  std::ifstream f("/proc/self/statm");
  long size = 0, resident = 0;
  f >> size >> resident;
  return resident;
}
}  // namespace

TEST(PackRoundTrip, AReleasedChunkOfAnOpenedPackLeavesResidentMemory) {
  std::vector<uint8_t> texels;
  PackBuilder b = big_mip_pack(texels);
  auto path = std::filesystem::path(::testing::TempDir()) / "meadow_reader_release.mpk";
  ASSERT_TRUE(write_pack(b, path));
  auto r = Pack::open(path);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  ASSERT_TRUE(r->texture_mip(0, 0, 0));
  const uint32_t chunk = *r->texture_mip(0, 0, 0);
  const auto stored = r->stored(chunk);
  ASSERT_TRUE(std::equal(stored.begin(), stored.end(), texels.begin(), texels.end()));
  const long before = resident_pages();
  r->release(chunk);
  const long after = resident_pages();
  const long chunk_pages = long(texels.size()) / ::sysconf(_SC_PAGESIZE);
  // The kernel counts resident pages in per-thread batches of up to 64 page events, so the
  // figure is near, not exact: half of the chunk's pages is far from "nothing left".
  EXPECT_GE(before - after, chunk_pages / 2) << "resident before " << before << ", after " << after;
  // In memory there is nothing to release, and nothing changes.
  auto m = Pack::from_bytes(b.serialize());
  ASSERT_TRUE(m.ok());
  m->release(chunk);
  EXPECT_EQ(m->stored(chunk)[7], texels[7]);
}

TEST(PackRoundTrip, AnOpenedPackStaysWholeWhenItsFileIsCutShortInPlace) {
  // What `cp` over an open pack does: the file is truncated, then written again. A reader that
  // mapped the file would fault (SIGBUS) on the next touch of the lost pages.
  std::vector<uint8_t> texels;
  PackBuilder b = big_mip_pack(texels);
  auto path = std::filesystem::path(::testing::TempDir()) / "meadow_reader_cut.mpk";
  ASSERT_TRUE(write_pack(b, path));
  auto r = Pack::open(path);
  ASSERT_TRUE(r.ok()) << r.error().describe();
  std::filesystem::resize_file(path, 100);
  const auto stored = r->stored(*r->texture_mip(0, 0, 0));
  EXPECT_TRUE(std::equal(stored.begin(), stored.end(), texels.begin(), texels.end()));
  // And the file as it is now is refused, with why.
  auto cut = Pack::open(path);
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().kind, ErrorKind::Truncated) << cut.error().describe();
}

TEST(PackRoundTrip, AMissingFileIsAnIoError) {
  auto r = Pack::open("/nonexistent/meadow.mpk");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::Io);
}

TEST(PackRoundTrip, UnknownOptionalChunksAreSkipped) {
  PackBuilder b = make_sample_builder();
  b.add_chunk(fourcc('F', 'U', 'T', 'R'), Codec::Raw, 0, {1, 2, 3, 4}, 4, 1, 4, 0, 0);
  auto r = open_bytes(b.serialize());
  ASSERT_TRUE(r.ok()) << r.error().describe();
  EXPECT_EQ(summarize(*r).unknown_chunks, 1u);
}

TEST(PackRoundTrip, DecodeRefusesAnOutputOfTheWrongSize) {
  auto r = open_bytes(make_sample_pack());
  ASSERT_TRUE(r.ok());
  std::vector<uint8_t> small(10);
  Status s = r->decode(kSampleVertices, small);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::InvalidArgument);
}

// ---- Rejections: file-level -----------------------------------------------------------------

TEST(PackReader, RejectsEveryTruncatedPrefix) {
  const auto full = make_sample_pack();
  ASSERT_FALSE(full.empty());
  for (size_t n = 0; n < full.size(); ++n) {
    auto r = open_bytes(std::vector<uint8_t>(full.begin(), full.begin() + n));
    ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes was accepted";
    ASSERT_EQ(r.error().kind, ErrorKind::Truncated) << n << ": " << r.error().describe();
  }
}

TEST(PackReader, RejectsTrailingBytes) {
  auto b = make_sample_pack();
  b.push_back(0);
  expect_rejected(b, ErrorKind::TrailingData);
}

TEST(PackReader, RejectsBytesAfterTheLastPayloadEvenWhenTheHeaderCountsThem) {
  auto b = make_sample_pack();
  b.resize(b.size() + 64, 0);
  auto h = header_of(b);
  h.file_size = b.size();
  write_at(b, 0, h);
  reseal(b);
  expect_rejected(b, ErrorKind::TrailingData);
}

TEST(PackReader, RejectsAFlippedByteInEachChunkWithThatChunksChecksum) {
  const auto good = make_sample_pack();
  const uint32_t n = header_of(good).toc_count;
  uint32_t flipped = 0;
  for (uint32_t i = 0; i < n; ++i) {
    ChunkEntry e = entry(good, i);
    if (e.stored_size == 0) continue;
    ++flipped;
    auto b = good;
    b[e.offset + e.stored_size / 2] ^= 0x10;
    Error err = expect_rejected(b, ErrorKind::ChecksumMismatch);
    EXPECT_EQ(err.chunk, int64_t(i));
    EXPECT_EQ(err.offset, e.offset);
  }
  EXPECT_GE(flipped, 20u) << "of " << n << " chunks";
}

TEST(PackReader, RejectsAFlippedBitAnywhere) {
  const auto good = make_sample_pack();
  ASSERT_FALSE(good.empty());
  for (size_t i = 0; i < good.size(); ++i) {
    auto b = good;
    b[i] ^= uint8_t(1u << (i % 8));
    auto r = open_bytes(std::move(b));
    ASSERT_FALSE(r.ok()) << "flip at byte " << i << " was accepted";
  }
}

TEST(PackReader, RejectsAFlippedPaddingByteByContentHash) {
  auto b = make_sample_pack();
  ChunkEntry layouts = entry(b, kSampleLayouts);  // 36 bytes, padded to 64
  ASSERT_NE(layouts.stored_size % kPayloadAlignment, 0u);
  b[layouts.offset + layouts.stored_size] = 0xAA;
  expect_rejected(b, ErrorKind::ContentHashMismatch);
}

TEST(PackReader, RejectsAChangedOptionalFlagByContentHash) {
  auto b = make_sample_pack();
  auto h = header_of(b);
  h.optional_flags ^= 1u << 9;
  write_at(b, 0, h);
  expect_rejected(b, ErrorKind::ContentHashMismatch);
}

TEST(PackReader, RejectsBadMagic) {
  auto b = make_sample_pack();
  b[0] = 'X';
  expect_rejected(b, ErrorKind::BadMagic);
}

TEST(PackReader, RejectsAnotherFormatVersion) {
  auto b = make_sample_pack();
  auto h = header_of(b);
  h.version = kFormatVersion + 1;
  write_at(b, 0, h);
  expect_rejected(b, ErrorKind::UnsupportedVersion);
}

TEST(PackReader, RejectsUnknownRequiredHeaderFlagsButNotOptionalOnes) {
  auto b = make_sample_pack();
  auto h = header_of(b);
  h.required_flags = 1u << 7;
  write_at(b, 0, h);
  expect_rejected(b, ErrorKind::UnknownRequiredFlag);

  b = make_sample_pack();
  h = header_of(b);
  h.optional_flags |= 1u << 20;
  write_at(b, 0, h);
  reseal(b);
  EXPECT_TRUE(open_bytes(b).ok());
}

TEST(PackReader, RejectsAnUnknownPackKind) {
  auto b = make_sample_pack();
  auto h = header_of(b);
  h.kind = 99;
  write_at(b, 0, h);
  expect_rejected(b, ErrorKind::BadEnum);
}

TEST(PackReader, RejectsATocThatRunsPastTheFile) {
  auto b = make_sample_pack();
  auto h = header_of(b);
  h.toc_count = uint32_t(b.size() / sizeof(ChunkEntry));
  write_at(b, 0, h);
  expect_rejected(b, ErrorKind::TocOutOfBounds);
}

// ---- Rejections: chunk table ----------------------------------------------------------------

TEST(PackReader, RejectsOverlappingChunks) {
  auto b = make_sample_pack();
  ChunkEntry a = entry(b, kSampleTextures), c = entry(b, kSampleFirstMip);
  c.offset = a.offset;  // two payloads at one place
  set_entry(b, kSampleFirstMip, c);
  Error e = expect_rejected(b, ErrorKind::ChunkOverlap);
  EXPECT_NE(e.chunk, Error::kNoChunk);
}

TEST(PackReader, RejectsAMisalignedChunk) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleMaterials);
  e.offset += 4;
  set_entry(b, kSampleMaterials, e);
  Error err = expect_rejected(b, ErrorKind::ChunkMisaligned);
  EXPECT_EQ(err.chunk, kSampleMaterials);
}

TEST(PackReader, RejectsAChunkOutsideTheFile) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleMaterials);
  e.offset = (b.size() + 64) / 64 * 64;
  set_entry(b, kSampleMaterials, e);
  expect_rejected(b, ErrorKind::ChunkOutOfBounds);

  b = make_sample_pack();
  e = entry(b, kSampleMaterials);
  e.stored_size = ~uint64_t(0) - 10;  // offset + size wraps around
  set_entry(b, kSampleMaterials, e);
  expect_rejected(b, ErrorKind::ChunkOutOfBounds);
}

TEST(PackReader, RejectsACountTimesStrideThatOverflows) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleVertices);
  e.count = uint64_t(1) << 62;
  e.stride = 20;
  set_entry(b, kSampleVertices, e);
  Error err = expect_rejected(b, ErrorKind::CountOverflow);
  EXPECT_EQ(err.chunk, kSampleVertices);
}

TEST(PackReader, RejectsACountThatDisagreesWithTheRawSize) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleLights);
  e.count += 1;
  set_entry(b, kSampleLights, e);
  expect_rejected(b, ErrorKind::BadStride);
}

TEST(PackReader, RejectsATableWithTheWrongStride) {
  PackBuilder b(PackKind::Scene);
  std::vector<uint8_t> rows(2 * 60);
  b.add_chunk(uint32_t(ChunkKind::Lights), Codec::Raw, kChunkRequired, rows, rows.size(), 2, 60, 0, 0);
  expect_rejected(b.serialize(), ErrorKind::BadStride);
}

TEST(PackReader, RejectsAnUnknownCodec) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleVertices);
  e.codec = 9;
  set_entry(b, kSampleVertices, e);
  expect_rejected(b, ErrorKind::BadCodec);
}

TEST(PackReader, RejectsACodecTheChunkKindCannotUse) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleIndices);
  e.codec = uint16_t(Codec::MeshoptVertex);
  set_entry(b, kSampleIndices, e);
  reseal(b);
  expect_rejected(b, ErrorKind::BadCodec);
}

TEST(PackReader, RejectsUnknownRequiredChunks) {
  PackBuilder b = make_sample_builder();
  b.add_chunk(fourcc('F', 'U', 'T', 'R'), Codec::Raw, kChunkRequired, {1, 2, 3, 4}, 4, 1, 4, 0, 0);
  expect_rejected(b.serialize(), ErrorKind::UnknownRequiredChunk);
}

TEST(PackReader, RejectsASecondChunkOfAOnceOnlyKind) {
  PackBuilder b = make_sample_builder();
  SceneSettings s{};
  s.fov_y_degrees = 60;
  s.near_plane = 0.1f;
  s.far_plane = 100;
  b.add_row(s);
  expect_rejected(b.serialize(), ErrorKind::DuplicateChunk);
}

// ---- Rejections: contents -------------------------------------------------------------------

TEST(PackReader, RejectsBadEnumsInTables) {
  {
    PackBuilder b(PackKind::Scene);
    Light l{};
    l.type = 7;
    l.range = 1;
    b.add_row(l);
    Error e = expect_rejected(b.serialize(), ErrorKind::BadEnum);
    EXPECT_NE(e.message.find("light type"), std::string::npos) << e.message;
  }
  {
    PackBuilder b(PackKind::Model);
    Material m{};
    m.base_color_texture = m.normal_texture = m.specular_texture = kNone;
    m.alpha_mode = 3;
    b.add_row(m);
    Error e = expect_rejected(b.serialize(), ErrorKind::BadEnum);
    EXPECT_NE(e.message.find("alpha mode"), std::string::npos) << e.message;
  }
  {
    PackBuilder b(PackKind::Model);
    VertexLayout l{};
    l.stride = 12;
    l.attribute_count = 1;
    l.attributes[0] = {uint8_t(Semantic::Position), 42, 0};
    b.add_row(l);
    Error e = expect_rejected(b.serialize(), ErrorKind::BadEnum);
    EXPECT_NE(e.message.find("attribute format"), std::string::npos) << e.message;
  }
}

TEST(PackReader, RejectsOutOfRangeIndicesInRawChunks) {
  PackBuilder b = make_sample_builder();
  std::vector<uint8_t> raw(6 * 2);
  const uint16_t idx[] = {0, 1, 2, 3, 36, 4};  // the sample has 36 vertices
  std::memcpy(raw.data(), idx, sizeof idx);
  b.add_chunk(uint32_t(ChunkKind::Indices), Codec::Raw, kChunkRequired, raw, 12, 6, 2,
              kSampleVertices, 0);
  Error e = expect_rejected(b.serialize(), ErrorKind::IndexOutOfRange);
  EXPECT_NE(e.message.find("36"), std::string::npos) << e.message;
}

TEST(PackReader, RejectsOutOfRangeIndicesInCodedChunks) {
  // Encode indices over a 36-vertex grid, then attach them to a 4-vertex chunk.
  auto bytes = make_sample_pack();
  PackBuilder tiny(PackKind::Model);
  SampleGeometry g = make_grid(2);
  tiny.add_row(read_at<VertexLayout>(bytes, entry(bytes, kSampleLayouts).offset));
  uint32_t v = tiny.add_vertices({reinterpret_cast<const uint8_t*>(g.vertices.data()),
                                  g.vertices.size() * sizeof(SampleVertex)},
                                 sizeof(SampleVertex), 0, Codec::Raw)
                   .value();
  ChunkEntry coded = entry(bytes, kSampleIndices);
  std::vector<uint8_t> stored(bytes.begin() + coded.offset,
                              bytes.begin() + coded.offset + coded.stored_size);
  tiny.add_chunk(uint32_t(ChunkKind::Indices), Codec::MeshoptIndex, kChunkRequired, stored,
                 coded.raw_size, coded.count, coded.stride, v, 0);
  expect_rejected(tiny.serialize(), ErrorKind::IndexOutOfRange);
}

TEST(PackReader, RejectsACorruptMeshoptPayloadWithValidChecksums) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleVertices);
  b[e.offset] = 0x00;  // the vertex codec's header byte
  reseal(b);
  Error err = expect_rejected(b, ErrorKind::DecodeFailed);
  EXPECT_EQ(err.chunk, kSampleVertices);
}

TEST(PackReader, DecodesPayloadsOnSeveralThreadsWithTheSameVerdict) {
  ReadOptions threads;
  threads.payload_jobs = 4;
  EXPECT_TRUE(Pack::from_bytes(make_sample_pack(), threads).ok());
  // Two corrupt payloads: on one thread or on several, the first in the file is the one named.
  auto b = make_sample_pack();
  b[entry(b, kSampleVertices).offset] = 0x00;  // the vertex codec's header byte
  b[entry(b, kSampleIndices).offset] = 0x00;   // the index codec's
  reseal(b);
  for (unsigned jobs : {1u, 2u, 4u, 64u}) {
    ReadOptions o;
    o.payload_jobs = jobs;
    auto r = Pack::from_bytes(b, o);
    ASSERT_FALSE(r.ok()) << jobs << " threads";
    EXPECT_EQ(r.error().kind, ErrorKind::DecodeFailed) << jobs << " threads: " << r.error().describe();
    EXPECT_EQ(r.error().chunk, kSampleVertices) << jobs << " threads";
  }
}

TEST(PackReader, RejectsReferencesToMissingRows) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleBatches);
  Batch batch = read_at<Batch>(b, e.offset);
  batch.material = 2;  // the sample has two materials
  write_at(b, e.offset, batch);
  reseal(b);
  Error err = expect_rejected(b, ErrorKind::BadReference);
  EXPECT_EQ(err.chunk, kSampleBatches);
  EXPECT_EQ(err.offset, e.offset + offsetof(Batch, material));
}

TEST(PackReader, RejectsABatchRangeBeyondItsIndexChunk) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleBatches);
  Batch batch = read_at<Batch>(b, e.offset + sizeof(Batch));
  batch.index_count = 9;  // the coarse chunk holds 6
  write_at(b, e.offset + sizeof(Batch), batch);
  reseal(b);
  expect_rejected(b, ErrorKind::BadReference);
}

TEST(PackReader, RejectsABaseVertexThatPushesIndicesOutOfRange) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleBatches);
  Batch batch = read_at<Batch>(b, e.offset + sizeof(Batch));
  batch.base_vertex = 1;  // the coarse LOD uses index 35 of 36 vertices
  write_at(b, e.offset + sizeof(Batch), batch);
  reseal(b);
  Error err = expect_rejected(b, ErrorKind::IndexOutOfRange);
  EXPECT_NE(err.message.find("base vertex"), std::string::npos) << err.message;
  EXPECT_EQ(err.chunk, kSampleBatches);
}

TEST(PackReader, RejectsAStringReferenceIntoTheMiddleOfAString) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleMeshes);
  Mesh m = read_at<Mesh>(b, e.offset);
  m.name.offset += 1;  // "rid"
  write_at(b, e.offset, m);
  reseal(b);
  expect_rejected(b, ErrorKind::BadString);
}

TEST(PackReader, RejectsATextureWithAMissingMip) {
  PackBuilder b(PackKind::Model);
  Texture t{{}, 4, 4, 3, 1, uint8_t(TextureFormat::RGBA8), 0, 0};
  b.add_row(t);
  std::vector<uint8_t> m0(64), m1(16);
  b.add_texture_mip(0, 0, 0, m0, 4);
  b.add_texture_mip(0, 0, 1, m1, 4);
  Error e = expect_rejected(b.serialize(), ErrorKind::MissingData);
  EXPECT_NE(e.message.find("mip 2"), std::string::npos) << e.message;
}

TEST(PackReader, RejectsAMipOfTheWrongSize) {
  PackBuilder b(PackKind::Model);
  Texture t{{}, 4, 4, 1, 1, uint8_t(TextureFormat::RGBA8), 0, 0};
  b.add_row(t);
  std::vector<uint8_t> m0(60);
  b.add_texture_mip(0, 0, 0, m0, 4);
  expect_rejected(b.serialize(), ErrorKind::BadStride);
}

TEST(PackReader, RejectsACompressedMipCountedInTexelsInsteadOfBlocks) {
  PackBuilder b(PackKind::Model);
  Texture t{{}, 8, 8, 1, 1, uint8_t(TextureFormat::BC1), kTextureSrgb, 0};
  b.add_row(t);
  std::vector<uint8_t> m0(32);  // four 8-byte blocks...
  b.add_texture_mip(0, 0, 0, m0, 4);  // ...written as 4-byte texels
  Error e = expect_rejected(b.serialize(), ErrorKind::BadStride);
  EXPECT_NE(e.message.find("expected 4 of 8"), std::string::npos) << e.message;
}

TEST(PackReader, ASmallCompressedMipIsOneBlock) {
  PackBuilder b(PackKind::Model);
  Texture t{{}, 8, 2, 4, 1, uint8_t(TextureFormat::BC3), 0, 0};  // 8x2, 4x1, 2x1, 1x1
  b.add_row(t);
  std::vector<uint8_t> two(32), one(16);
  b.add_texture_mip(0, 0, 0, two, 16);
  for (uint32_t mip = 1; mip < 4; ++mip) b.add_texture_mip(0, 0, mip, one, 16);
  auto r = Pack::from_bytes(b.serialize());
  EXPECT_TRUE(r.ok()) << r.error().describe();
}

TEST(PackReader, RejectsSrgbOnAFormatWithoutAnSrgbForm) {
  PackBuilder b(PackKind::Model);
  Texture t{{}, 4, 4, 1, 1, uint8_t(TextureFormat::BC5), kTextureSrgb | kTextureNormalMap, 0};
  b.add_row(t);
  std::vector<uint8_t> m0(16);
  b.add_texture_mip(0, 0, 0, m0, 16);
  Error e = expect_rejected(b.serialize(), ErrorKind::BadValue);
  EXPECT_NE(e.message.find("BC5 has no sRGB form"), std::string::npos) << e.message;
}

TEST(PackReader, RejectsAPackOfTheOldFormatVersionAndSaysToCookAgain) {
  auto b = make_sample_pack();
  FileHeader h = read_at<FileHeader>(b, 0);
  h.version = 1;
  write_at(b, 0, h);
  reseal(b);
  Error e = expect_rejected(b, ErrorKind::UnsupportedVersion);
  EXPECT_NE(e.message.find("version 1 is not supported"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("cook it again"), std::string::npos) << e.message;
}

TEST(PackReader, RejectsAPackReferenceThatIsNotAPlainFileName) {
  for (const char* name : {"sub/static.mpk", "../static.mpk", "/etc/passwd", ".."}) {
    PackBuilder b(PackKind::Scene);
    PackRef ref{b.add_string(name), uint16_t(PackKind::Static), 0, 1, 64};
    b.add_row(ref);
    Error e = expect_rejected(b.serialize(), ErrorKind::BadString);
    EXPECT_NE(e.message.find("is not a plain file name"), std::string::npos) << name << ": " << e.message;
  }
}

TEST(PackReader, RejectsUnknownLightFlags) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleLights);
  Light l = read_at<Light>(b, e.offset + 3 * sizeof(Light));
  EXPECT_EQ(l.flags, kLightNightOnly) << "the sample's first street lamp";
  l.flags = kLightNightOnly | 0x40;
  write_at(b, e.offset + 3 * sizeof(Light), l);
  reseal(b);
  Error err = expect_rejected(b, ErrorKind::BadValue);
  EXPECT_NE(err.message.find("Lights row 3: unknown light flags 64"), std::string::npos) << err.message;
}

TEST(PackReader, RejectsNonFiniteValues) {
  auto b = make_sample_pack();
  ChunkEntry e = entry(b, kSampleLights);
  Light l = read_at<Light>(b, e.offset);
  l.color[1] = std::numeric_limits<float>::quiet_NaN();
  write_at(b, e.offset, l);
  reseal(b);
  expect_rejected(b, ErrorKind::BadValue);
}

// ---- Camera bounds and the ground --------------------------------------------------------

namespace {
// A static pack holding only a ground grid (and a scene pack only camera bounds), to break.
std::vector<uint8_t> ground_pack(GroundGrid grid, std::vector<float> heights) {
  PackBuilder b(PackKind::Static);
  b.add_ground(grid, heights);
  return b.serialize();
}
const GroundGrid kGrid{{0, 0}, 1, 2, 2, 0, 1, 0};
std::vector<uint8_t> camera_pack(CameraBounds c) {
  PackBuilder b(PackKind::Scene);
  b.add_row(c);
  return b.serialize();
}
}  // namespace

TEST(PackReader, AcceptsAGroundWithNoGroundSamplesAndCameraBoundsWithoutABox) {
  auto g = open_bytes(ground_pack(kGrid, {0, kNoGround, 1, 0.5f}));
  EXPECT_TRUE(g.ok()) << g.error().describe();
  auto c = open_bytes(camera_pack({{0, 0, 0}, {0, 0, 0}, 2, 0}));
  EXPECT_TRUE(c.ok()) << c.error().describe();
}

TEST(PackReader, RejectsGroundSamplesThatAreNaNInfiniteOrOutOfRange) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1.5f, -0.5f}) {
    Error e = expect_rejected(ground_pack(kGrid, {0, bad, 1, 0.5f}), ErrorKind::BadValue);
    EXPECT_NE(e.message.find("GroundHeights sample 1"), std::string::npos) << bad << ": " << e.message;
  }
}

TEST(PackReader, RejectsGroundHeightsOfAnotherCountThanTheGrid) {
  Error e = expect_rejected(ground_pack(kGrid, {0, 1, 1}), ErrorKind::BadStride);
  EXPECT_NE(e.message.find("GroundHeights holds 3 samples, its grid 4"), std::string::npos) << e.message;
}

TEST(PackReader, RejectsAGroundGridOfBadSizeOrPlacement) {
  auto with = [](auto change) {
    GroundGrid g = kGrid;
    change(g);
    return g;
  };
  const GroundGrid bad[] = {
      with([](GroundGrid& g) { g.columns = 1; }),
      with([](GroundGrid& g) { g.rows = kMaxGroundSamples + 1; }),
      with([](GroundGrid& g) { g.cell_size = 0; }),
      with([](GroundGrid& g) { g.cell_size = std::numeric_limits<float>::quiet_NaN(); }),
      with([](GroundGrid& g) { g.cell_size = 3e38f; g.columns = 3; }),  // the far edge is infinite
      with([](GroundGrid& g) { g.origin[1] = std::numeric_limits<float>::infinity(); }),
      with([](GroundGrid& g) { g.min_height = 2; }),
      with([](GroundGrid& g) { g.reserved = 1; }),
  };
  for (const GroundGrid& g : bad) {
    std::vector<float> heights(size_t(g.columns) * g.rows, 0.5f);
    expect_rejected(ground_pack(g, heights), ErrorKind::BadValue);
  }
}

TEST(PackReader, RejectsAGroundGridWithoutHeightsAndHeightsWithoutAGrid) {
  PackBuilder a(PackKind::Static);
  a.add_row(kGrid);
  expect_rejected(a.serialize(), ErrorKind::MissingData);
  PackBuilder b(PackKind::Static);
  const float h[4] = {};
  b.add_chunk(uint32_t(ChunkKind::GroundHeights), Codec::Raw, kChunkRequired,
              std::vector<uint8_t>(reinterpret_cast<const uint8_t*>(h), reinterpret_cast<const uint8_t*>(h) + 16), 16, 4,
              4, 0, 0);
  expect_rejected(b.serialize(), ErrorKind::MissingData);
}

TEST(PackReader, RejectsCameraBoundsThatAreInvertedNonFiniteOrNegative) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  expect_rejected(camera_pack({{0, 5, 0}, {1, 4, 1}, 1, kCameraBox}), ErrorKind::BadValue);     // min y > max y
  expect_rejected(camera_pack({{0, nan, 0}, {1, 4, 1}, 1, kCameraBox}), ErrorKind::BadValue);   // NaN
  expect_rejected(camera_pack({{0, 0, 0}, {1, 4, 1}, -1, kCameraBox}), ErrorKind::BadValue);    // below the ground
  expect_rejected(camera_pack({{0, 0, 0}, {1, 4, 1}, nan, kCameraBox}), ErrorKind::BadValue);
  expect_rejected(camera_pack({{0, 0, 0}, {1, 4, 1}, 1, 0}), ErrorKind::BadValue);             // a box, unflagged
  expect_rejected(camera_pack({{0, 0, 0}, {1, 4, 1}, 1, kCameraBox | 4}), ErrorKind::BadEnum);
}

// Random multi-byte damage, resealed so that it reaches the content checks. Under the asan
// preset this is the test that proves "never reads out of bounds, whatever the bytes".
TEST(PackReader, SurvivesRandomDamageBehindValidChecksums) {
  const auto good = make_sample_pack();
  std::mt19937 rng(1234);
  int rejected = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    auto b = good;
    int flips = 1 + int(rng() % 8);
    for (int k = 0; k < flips; ++k) b[rng() % b.size()] = uint8_t(rng());
    reseal(b);
    auto r = open_bytes(std::move(b));
    if (!r.ok()) {
      ++rejected;
      continue;
    }
    // Whatever was accepted must be safe to use in full.
    for (uint32_t i = 0; i < r->chunks().size(); ++i) {
      std::vector<uint8_t> out(r->chunks()[i].raw_size);
      (void)r->decode(i, out);
    }
    (void)summarize(*r);
  }
  EXPECT_GT(rejected, 100);
}
