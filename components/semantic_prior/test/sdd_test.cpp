#include "harc/semantic_prior/sdd.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include "test_dir.hpp"

using namespace harc::semantic_prior;
using harc::semantic_prior::test::error_of;
using harc::semantic_prior::test::TempDir;
using harc::semantic_prior::test::write_text;
using ::testing::HasSubstr;

namespace {

// Lines in the layout of SDD's annotations.txt (e.g. bookstore/video0): track 0 walks right,
// its frame 20 was interpolated, frame 30 it is lost; track 1 is a biker.
const char* kAnnotations =
    "0 100 200 110 220 0 0 0 0 \"Pedestrian\"\n"
    "0 110 200 120 220 10 0 0 0 \"Pedestrian\"\n"
    "0 120 200 130 220 20 0 1 1 \"Pedestrian\"\n"
    "0 130 200 140 220 30 1 0 0 \"Pedestrian\"\n"
    "1 0 0 20 40 0 0 0 0 \"Biker\"\n"
    "1 40 0 60 40 15 0 0 0 \"Biker\"\n"
    "\n";

}  // namespace

TEST(Sdd, ReadsTheTenColumns) {
  TempDir dir;
  write_text(dir.file("annotations.txt"), kAnnotations);
  const auto rows = read_sdd_annotations(dir.file("annotations.txt"));
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[2].track_id, 0);
  EXPECT_DOUBLE_EQ(rows[2].xmin, 120);
  EXPECT_DOUBLE_EQ(rows[2].ymax, 220);
  EXPECT_EQ(rows[2].frame, 20);
  EXPECT_FALSE(rows[2].lost);
  EXPECT_TRUE(rows[2].occluded);
  EXPECT_TRUE(rows[2].generated);
  EXPECT_TRUE(rows[3].lost);
  EXPECT_EQ(rows[4].label, "Biker");
}

TEST(Sdd, TrajectoriesAreBoxCentresInMetresDroppingLostRows) {
  const auto rows = parse_sdd_annotations(kAnnotations, "a.txt");
  const SddScale scale{0.05, 10.0};
  const auto tracks = sdd_trajectories(rows, scale);
  ASSERT_EQ(tracks.size(), 2u);
  const Trajectory& ped = tracks[0];
  EXPECT_EQ(ped.label, "Pedestrian");
  ASSERT_EQ(ped.points.size(), 3u);  // frame 30 is lost
  EXPECT_DOUBLE_EQ(ped.points[0].x, 105 * 0.05);
  EXPECT_DOUBLE_EQ(ped.points[0].y, 210 * 0.05);
  EXPECT_DOUBLE_EQ(ped.points[1].t, 1.0);  // frame 10 at 10 fps
  EXPECT_DOUBLE_EQ(ped.points[2].x, 125 * 0.05);

  SddTrackOptions no_generated;
  no_generated.keep_generated = false;
  EXPECT_EQ(sdd_trajectories(rows, scale, no_generated)[0].points.size(), 2u);

  SddTrackOptions bikers;
  bikers.labels = {"Biker"};
  const auto only = sdd_trajectories(rows, scale, bikers);
  ASSERT_EQ(only.size(), 1u);
  EXPECT_EQ(only[0].track_id, 1);

  SddTrackOptions short_gaps;
  short_gaps.max_gap_s =
      1.2;  // the biker's rows are 1.5 s apart: split into single points, dropped
  EXPECT_EQ(sdd_trajectories(rows, scale, short_gaps).size(), 1u);
}

TEST(Sdd, MalformedLinesNameTheFileAndLine) {
  using E = harc::ConfigError;
  const std::string good = "0 1 2 3 4 5 0 0 0 \"Pedestrian\"\n";
  EXPECT_THAT(error_of<E>([&] {
                parse_sdd_annotations(good + good + "0 1 2 3 4 5 0 0 \"Pedestrian\"\n", "a.txt");
              }),
              HasSubstr("a.txt:3: 9 columns"));
  EXPECT_THAT(error_of<E>([&] {
                parse_sdd_annotations(good + "0 1 x 3 4 5 0 0 0 \"Pedestrian\"\n", "a.txt");
              }),
              HasSubstr("a.txt:2: ymin 'x'"));
  EXPECT_THAT(
      error_of<E>([&] { parse_sdd_annotations("0 1 2 3 4 5 2 0 0 \"Pedestrian\"\n", "a.txt"); }),
      HasSubstr("a.txt:1: lost '2'"));
  EXPECT_THAT(
      error_of<E>([&] { parse_sdd_annotations("0 1 2 3 4 5 0 0 0 Pedestrian\n", "a.txt"); }),
      HasSubstr("a.txt:1: label Pedestrian is not"));
  EXPECT_THAT(error_of<E>([&] { parse_sdd_annotations("0 9 2 3 4 5 0 0 0 \"Biker\"\n", "a.txt"); }),
              HasSubstr("max < min"));
  EXPECT_THAT(
      error_of<E>([&] { parse_sdd_annotations("-1 1 2 3 4 5 0 0 0 \"Biker\"\n", "a.txt"); }),
      HasSubstr("track_id '-1'"));
  const auto twice = parse_sdd_annotations(good + good, "a.txt");
  EXPECT_THAT(error_of<E>([&] {
                sdd_trajectories(twice, {0.1, 30.0}, {}, "a.txt");
              }),
              HasSubstr("a.txt: track 0 has two rows for frame 5"));
}

TEST(Sdd, ScaleFileRoundTripsAndNamesItsMistakes) {
  TempDir dir;
  write_sdd_scale(dir.file("scale.yaml"), {0.0365, 29.97});
  const SddScale s = read_sdd_scale(dir.file("scale.yaml"));
  EXPECT_DOUBLE_EQ(s.metres_per_pixel, 0.0365);
  EXPECT_DOUBLE_EQ(s.fps, 29.97);
  write_text(dir.file("b.yaml"), "scale: 0.04\n");
  EXPECT_DOUBLE_EQ(read_sdd_scale(dir.file("b.yaml")).fps, 30.0);
  write_text(dir.file("c.yaml"), "fps: 30\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_sdd_scale(dir.file("c.yaml")); }),
              HasSubstr("scale"));
  write_text(dir.file("d.yaml"), "fps: 30\nscale: 0\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_sdd_scale(dir.file("d.yaml")); }),
              HasSubstr("d.yaml:2:"));
}

TEST(Sdd, WriterOutputReadsBack) {
  TempDir dir;
  const auto rows = parse_sdd_annotations(kAnnotations, "a.txt");
  write_sdd_annotations(dir.file("out.txt"), rows);
  const auto back = read_sdd_annotations(dir.file("out.txt"));
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].track_id, rows[i].track_id);
    EXPECT_EQ(back[i].frame, rows[i].frame);
    EXPECT_DOUBLE_EQ(back[i].xmin, rows[i].xmin);
    EXPECT_EQ(back[i].generated, rows[i].generated);
    EXPECT_EQ(back[i].label, rows[i].label);
  }
}
