// The roadmap cache: built once, loaded while the cell file and options are unchanged,
// rebuilt when either changes, rebuilt with a warning when the file is damaged.
#include "planner_fixture.hpp"

#include "harc/manipulator_planner/roadmap_cache.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

bool has_warning(harc::Diagnostics& d) {
  bool warned = false;
  for (const auto& line : d.take()) warned |= line.level == harc::LogLevel::kWarn;
  return warned;
}

class RoadmapCache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("harc_roadmap_cache_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    cell_file_ = (dir_ / "cell.yaml").string();
    write(cell_file_, slurp(HARC_CELL_DIR "/thesis_cell.yaml"));
    options_.nodes = 30;
    options_.seed = 3;
  }
  void TearDown() override { fs::remove_all(dir_); }
  mp::CachedRoadmap load() {
    return mp::load_or_build_roadmap(cell_file_, (dir_ / "cache").string(), options_, diag_);
  }
  fs::path dir_;
  std::string cell_file_;
  mp::RoadmapOptions options_;
  harc::Diagnostics diag_;
};

}  // namespace

TEST_F(RoadmapCache, LoadedWhileUnchangedRebuiltWhenTheCellChanges) {
  const mp::CachedRoadmap first = load();
  EXPECT_EQ(first.outcome, mp::CacheOutcome::kBuilt);
  EXPECT_GT(first.build_time_s, 0.0);
  ASSERT_TRUE(fs::exists(first.cache_file));
  const mp::CachedRoadmap second = load();
  EXPECT_EQ(second.outcome, mp::CacheOutcome::kLoaded);
  EXPECT_EQ(second.roadmap.nodes, first.roadmap.nodes);
  EXPECT_EQ(second.roadmap.edges, first.roadmap.edges);
  EXPECT_EQ(second.roadmap.named, first.roadmap.named);
  // Move the feeder 5 cm: another cell, another roadmap key.
  std::string text = slurp(cell_file_);
  const std::string feeder = "xyz: [0.60, 1.05, 0.865]";
  ASSERT_NE(text.find(feeder), std::string::npos);
  text.replace(text.find(feeder), feeder.size(), "xyz: [0.65, 1.05, 0.865]");
  write(cell_file_, text);
  EXPECT_EQ(load().outcome, mp::CacheOutcome::kRebuiltStale);
  EXPECT_EQ(load().outcome, mp::CacheOutcome::kLoaded);
  // Another option: rebuilt too.
  options_.seed = 4;
  EXPECT_EQ(load().outcome, mp::CacheOutcome::kRebuiltStale);
  EXPECT_FALSE(has_warning(diag_));
}

TEST_F(RoadmapCache, DamagedFileRebuiltWithAWarning) {
  const mp::CachedRoadmap first = load();
  const std::string good = slurp(first.cache_file);
  // One flipped bit in a joint angle, a truncated file, a wrong magic, an empty file.
  std::string flipped = good;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x10);
  for (const std::string& bad :
       {flipped, good.substr(0, good.size() / 2), "XARCRMAP" + good.substr(8), std::string()}) {
    write(first.cache_file, bad);
    const mp::CachedRoadmap again = load();
    EXPECT_EQ(again.outcome, mp::CacheOutcome::kRebuiltDamaged);
    EXPECT_EQ(again.roadmap.nodes, first.roadmap.nodes);
    EXPECT_TRUE(has_warning(diag_));
    EXPECT_EQ(slurp(first.cache_file), good) << "the rebuilt cache is written back";
  }
}

TEST(RoadmapCodec, RoundTripAndRejections) {
  mp::Roadmap r;
  r.nodes = {mp::Joints{0, 1, 2, 3, 4, 5}, mp::Joints{-1, -2, -3, 0.5, 0.25, 0.125}};
  r.edges = {{0, 1}};
  r.named = {{"home", 1}};
  const std::string bytes = mp::encode_roadmap(r, 42);
  std::uint64_t key = 0;
  const mp::Roadmap back = mp::decode_roadmap(bytes, &key);
  EXPECT_EQ(key, 42u);
  EXPECT_EQ(back.nodes, r.nodes);
  EXPECT_EQ(back.edges, r.edges);
  EXPECT_EQ(back.named, r.named);
  EXPECT_THROW(mp::decode_roadmap(bytes + "x", &key), harc::FormatError);
  EXPECT_THROW(mp::decode_roadmap(bytes.substr(0, 20), &key), harc::FormatError);
  EXPECT_NE(mp::roadmap_key("a", {}), mp::roadmap_key("b", {}));
}
