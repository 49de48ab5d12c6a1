#include "harc/semantic_prior/dataset.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <filesystem>

#include "harc/semantic_prior/npy.hpp"
#include "test_dir.hpp"

using namespace harc::semantic_prior;
using harc::semantic_prior::test::error_of;
using harc::semantic_prior::test::TempDir;
using harc::semantic_prior::test::write_text;
using ::testing::HasSubstr;

TEST(Dataset, SceneFolderFromAnnotationsToPriorsAndBack) {
  TempDir dir;
  SemanticMap map;
  map.width = 20;
  map.height = 10;
  map.cells.assign(200, 0);
  write_semantic_map(map, dir.file("map.yaml"));
  // A pedestrian crossing the map along row 5 at 10 px per 0.4 m cell, 1 m/s.
  std::string text;
  for (int f = 0; f < 8; ++f) {
    const int x = 5 + 25 * f;  // px at 0.04 m/px: 1 m per 25 px per second at 1 fps
    text += "3 " + std::to_string(x - 2) + " 53 " + std::to_string(x + 2) + " 57 " +
            std::to_string(f) + " 0 0 0 \"Pedestrian\"\n";
  }
  write_text(dir.file("annotations.txt"), text);
  write_sdd_scale(dir.file("scale.yaml"), {0.04, 1.0});
  const GroundTruthPriors gt = priors_from_annotations(dir.path(), {}, {});
  EXPECT_NEAR(gt.occupancy.sum(), 1.0, 1e-5);
  EXPECT_TRUE(gt.mask[5 * 20 + 5]);
  EXPECT_NEAR(gt.speed.at(5, 5), 1.0, 0.05);

  write_scene_priors(dir.path(), gt, map);
  for (const char* f : {"occupancy.npy", "stop.npy", "speed.npy", "mask.npy", "occupancy.png",
                        "stop.png", "speed.png", "preview.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(f))) << f;
  }
  const ScenePriors back = read_scene_priors(dir.path());
  EXPECT_EQ(back.occupancy.values, gt.occupancy.values);
  EXPECT_EQ(back.speed.values, gt.speed.values);
  EXPECT_EQ(back.mask, gt.mask);

  write_npy(dir.file("stop.npy"), FloatGrid(3, 3));
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_scene_priors(dir.path()); }),
              HasSubstr("different shapes"));
}

TEST(Dataset, IndexRoundTripsAndNamesItsMistakes) {
  TempDir dir;
  DatasetIndex index;
  index.scenes = {{"scene_000_quad", "quad", "scene_000_quad"},
                  {"scene_001_park", "park", "scene_001_park"}};
  index.unlabelled = {"unlabelled/map_00000.yaml"};
  write_dataset_index(dir.file("index.yaml"), index);
  const DatasetIndex back = read_dataset_index(dir.file("index.yaml"));
  ASSERT_EQ(back.scenes.size(), 2u);
  EXPECT_EQ(back.scenes[1].layout, "park");
  EXPECT_EQ(back.unlabelled, index.unlabelled);
  write_dataset_index(dir.file("empty.yaml"), DatasetIndex{});
  EXPECT_TRUE(read_dataset_index(dir.file("empty.yaml")).scenes.empty());
  write_text(dir.file("bad.yaml"), "scenes:\n  - {name: a, layout: b}\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_dataset_index(dir.file("bad.yaml")); }),
              HasSubstr("bad.yaml:2:"));
}
