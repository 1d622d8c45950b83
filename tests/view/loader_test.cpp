// The viewer's pack loader, without GL: it reads packs off the render thread and notices, on
// its own thread, when the cooker replaces one.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <unistd.h>

#include "../pack/sample_pack.h"
#include "loader.h"
#include "meadow/pack/writer.h"

using namespace meadow;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() / (std::string("meadow_loader_") + std::to_string(::getpid()) + "_" + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Waits for the loader's next result, up to `limit`.
std::optional<view::Loader::Result> next_result(view::Loader& loader, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (auto r = loader.poll()) return r;
    loader.wait(std::chrono::milliseconds(50));
  }
  return std::nullopt;
}

}  // namespace

TEST(Loader, AWatchedPackThatIsReplacedIsLoadedAgainWithoutBeingAsked) {
  const fs::path d = fresh_dir(), p = d / "static.mpk";
  ASSERT_TRUE(pack::write_pack(test::make_sample_builder(), p));
  view::Loader loader;
  loader.request(p);
  auto first = next_result(loader, std::chrono::seconds(10));
  ASSERT_TRUE(first.has_value());
  ASSERT_TRUE(first->pack) << first->error;

  // Untouched: nothing comes, however long the loader watches.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(loader.poll().has_value()) << "an unchanged pack is not read again";
  EXPECT_FALSE(loader.busy());

  // Replaced, as the cooker replaces it (a new file renamed over the old).
  pack::PackBuilder other = test::make_sample_builder(pack::PackKind::Static);
  ASSERT_TRUE(pack::write_pack(other, p));
  auto second = next_result(loader, std::chrono::seconds(10));
  ASSERT_TRUE(second.has_value()) << "the replaced pack was not noticed";
  ASSERT_TRUE(second->pack) << second->error;
  EXPECT_EQ(second->pack->pack.kind(), pack::PackKind::Static);
  EXPECT_NE(second->stamp, first->stamp);
}
