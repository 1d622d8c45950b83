// The --stats figures without GL: percentiles, what a counted frame adds, and the JSON's fields
// in the order the file has them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stats_log.h"

using namespace meadow;

namespace {

view::FrameStats frame(uint64_t draws, uint64_t triangles, std::vector<view::PassStats> passes) {
  view::FrameStats s;
  s.draw_calls = draws;
  s.triangles = triangles;
  s.instances = draws * 2;
  s.fs_invocations = triangles * 10;
  s.fragments_shaded = triangles * 5;
  s.passes = std::move(passes);
  return s;
}

}  // namespace

TEST(Percentile, IsTheNearestRankOfTheSortedValues) {
  EXPECT_EQ(view::percentile({}, 0.5), 0.0);
  EXPECT_EQ(view::percentile({7}, 0.95), 7.0);
  EXPECT_EQ(view::percentile({5, 1, 4, 2, 3}, 0.5), 3.0);
  EXPECT_EQ(view::percentile({5, 1, 4, 2, 3}, 0.0), 1.0);
  EXPECT_EQ(view::percentile({5, 1, 4, 2, 3}, 1.0), 5.0);
  // Ten values: the 95th percentile rounds 8.55 to rank 9, the largest.
  EXPECT_EQ(view::percentile({10, 9, 8, 7, 6, 5, 4, 3, 2, 1}, 0.95), 10.0);
  EXPECT_EQ(view::percentile({1, 2, 3, 4}, 0.5), 3.0) << "rank 1.5 rounds up";
}

TEST(StatsLog, KeepsEachCountedFramesFiguresOnlyWhenAskedTo) {
  view::StatsLog log;
  log.record(2.0, frame(3, 100, {}));
  EXPECT_TRUE(log.per_frame.empty()) << "a window counts every frame and keeps none";
  log.keep_frames = true;
  log.record(4.0, frame(5, 50, {{"opaque", 1.5, 0.25, 900, 4}}));
  ASSERT_EQ(log.per_frame.size(), 1u);
  const auto& f = log.per_frame[0];
  EXPECT_EQ(f["cpu_ms"], 4.0);
  EXPECT_EQ(f["fragments_shaded"], 250);
  EXPECT_EQ(f["invocations"], 500);
  EXPECT_EQ(f["gpu_ms"]["opaque"], 1.5);
  EXPECT_EQ(f["pass_invocations"]["opaque"], 900);
  EXPECT_EQ(log.max_draws, 5u);
  EXPECT_EQ(log.max_tris, 100u) << "the most of any frame, not the last";
  EXPECT_EQ(log.last.draw_calls, 5u);
}

TEST(StatsLog, JsonHasEveryFieldInTheFilesOrder) {
  view::StatsLog log;
  log.keep_frames = true;
  log.drawn = 4;
  log.first_frame_ms = 120;
  log.loaded_ms = 300;
  log.record(10, frame(2, 40, {{"prepass", 1, 0.5, 100, 1}, {"opaque", 3, 1, 300, 2}}));
  log.record(30, frame(6, 80, {{"opaque", 5, 2, 500, 4}, {"sky", 0.5, 0.1, 20, 1}}));
  log.record(20, frame(4, 60, {{"opaque", 4, 3, 400, 3}}));
  const view::StatsContext context{.renderer = "llvmpipe", .width = 20, .height = 10, .samples = 4,
                                   .bytes_uploaded = 1234, .peak_rss_bytes = 4096,
                                   .camera_position = {1, 2, 3}, .camera_target = {1, 2, 4}};
  const nlohmann::ordered_json j = log.json(context);

  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  const std::vector<std::string> expected{
      "renderer", "size", "samples", "frames", "frames_drawn", "time_to_first_frame_ms",
      "time_to_fully_loaded_ms", "cpu_frame_ms", "gpu_ms", "pass_cpu_ms", "pass_fragments", "draw_calls",
      "pass_draw_calls", "triangles", "instances_drawn", "instance_lods", "culled", "thinned", "fragments",
      "bytes_uploaded", "peak_rss_bytes", "camera", "per_frame"};
  EXPECT_EQ(keys, expected);

  EXPECT_EQ(j["renderer"], "llvmpipe");
  EXPECT_EQ(j["size"], nlohmann::ordered_json({20, 10}));
  EXPECT_EQ(j["samples"], 4);
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["frames_drawn"], 4);
  EXPECT_EQ(j["time_to_first_frame_ms"], 120.0);
  EXPECT_EQ(j["cpu_frame_ms"]["median"], 20.0);
  EXPECT_EQ(j["cpu_frame_ms"]["p95"], 30.0);
  EXPECT_EQ(j["cpu_frame_ms"]["max"], 30.0);
  // Passes first seen first; each a median over the frames it ran in.
  std::vector<std::string> passes;
  for (const auto& [key, value] : j["gpu_ms"].items()) passes.push_back(key);
  EXPECT_EQ(passes, (std::vector<std::string>{"prepass", "opaque", "sky"}));
  EXPECT_EQ(j["gpu_ms"]["opaque"], 4.0);
  EXPECT_EQ(j["pass_cpu_ms"]["opaque"], 2.0);
  EXPECT_EQ(j["pass_fragments"]["opaque"], 400);
  EXPECT_EQ(j["pass_fragments"]["sky"], 20);
  EXPECT_EQ(j["draw_calls"], nlohmann::ordered_json({{"last", 4}, {"max", 6}}));
  EXPECT_EQ(j["pass_draw_calls"], nlohmann::ordered_json({{"opaque", 3}})) << "the last frame's";
  EXPECT_EQ(j["triangles"]["max"], 80);
  EXPECT_EQ(j["instances_drawn"], 8);
  EXPECT_EQ(j["fragments"]["shaded"]["last"], 300);
  EXPECT_EQ(j["fragments"]["shaded"]["per_pixel"], 1.5);
  EXPECT_EQ(j["fragments"]["invocations"]["max"], 800);
  EXPECT_EQ(j["fragments"]["invocations"]["per_pixel"], 3.0);
  EXPECT_EQ(j["bytes_uploaded"], 1234);
  EXPECT_EQ(j["peak_rss_bytes"], 4096);
  EXPECT_EQ(j["camera"]["position"], nlohmann::ordered_json({1.0, 2.0, 3.0}));
  EXPECT_EQ(j["camera"]["target"], nlohmann::ordered_json({1.0, 2.0, 4.0}));
  ASSERT_EQ(j["per_frame"].size(), 3u);
  EXPECT_EQ(j["per_frame"][1]["cpu_ms"], 30.0);
}
