#include "harc/semantic_prior/campus.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "harc/semantic_prior/crowd_sim.hpp"
#include "harc/semantic_prior/ground_truth.hpp"

using namespace harc::semantic_prior;

namespace {

CrowdConfig short_crowd() {
  CrowdConfig c;
  c.duration_s = 120.0;
  c.agents_per_minute = 30.0;
  return c;
}

std::uint8_t class_at(const SemanticMap& m, double x, double y) {
  const int col = std::clamp(static_cast<int>(x / m.resolution), 0, m.width - 1);
  const int row = std::clamp(static_cast<int>(y / m.resolution), 0, m.height - 1);
  return m.at(row, col);
}

}  // namespace

TEST(Campus, AtLeastEightLayoutFamilies) {
  const auto& names = campus_layouts();
  EXPECT_GE(names.size(), 8u);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  Rng rng(1);
  EXPECT_THROW(generate_campus("moon_base", {}, rng), harc::InvalidArgument);
  CampusConfig tiny;
  tiny.size = 16;
  EXPECT_THROW(generate_campus("quad", tiny, rng), harc::InvalidArgument);
}

TEST(Campus, EveryFamilyDrawsAll13ClassesAndPlacesOfEachKind) {
  std::vector<std::size_t> across(kNumClasses, 0);
  for (const std::string& layout : campus_layouts()) {
    for (std::uint64_t seed : {1u, 2u}) {
      Rng rng(seed);
      const CampusScene scene = generate_campus(layout, {}, rng);
      ASSERT_NO_THROW(validate(scene.map));
      const auto h = scene.map.class_histogram();
      for (int c = 0; c < kNumClasses; ++c) {
        across[static_cast<std::size_t>(c)] += h[static_cast<std::size_t>(c)];
        EXPECT_GT(h[static_cast<std::size_t>(c)], 0u)
            << layout << " seed " << seed << " lacks " << class_name(c);
      }
      std::set<PlaceKind> kinds;
      for (const Place& p : scene.places) kinds.insert(p.kind);
      EXPECT_EQ(kinds.size(), 4u) << layout;
    }
  }
  for (int c = 0; c < kNumClasses; ++c) EXPECT_GT(across[static_cast<std::size_t>(c)], 0u);
}

TEST(Campus, DeterministicForASeedAndDifferentAcrossSeeds) {
  for (const std::string& layout : {std::string("quad"), std::string("terraces")}) {
    Rng a(42), b(42), c(43);
    const CampusScene sa = generate_campus(layout, {}, a);
    const CampusScene sb = generate_campus(layout, {}, b);
    const CampusScene sc = generate_campus(layout, {}, c);
    EXPECT_EQ(sa.map.cells, sb.map.cells);
    EXPECT_NE(sa.map.cells, sc.map.cells);
    const CrowdResult ra = simulate_crowd(sa, short_crowd(), a);
    const CrowdResult rb = simulate_crowd(sb, short_crowd(), b);
    ASSERT_EQ(ra.rows.size(), rb.rows.size());
    ASSERT_GT(ra.rows.size(), 100u);
    for (std::size_t i = 0; i < ra.rows.size(); ++i) {
      ASSERT_EQ(ra.rows[i].track_id, rb.rows[i].track_id);
      ASSERT_EQ(ra.rows[i].frame, rb.rows[i].frame);
      ASSERT_DOUBLE_EQ(ra.rows[i].xmin, rb.rows[i].xmin);
      ASSERT_DOUBLE_EQ(ra.rows[i].ymax, rb.rows[i].ymax);
    }
  }
}

TEST(Crowd, PeopleOnFootKeepOffRoadsAndBikersAreFaster) {
  Rng rng(5);
  const CampusScene scene = generate_campus("grid_blocks", {}, rng);
  CrowdConfig cfg = short_crowd();
  cfg.duration_s = 300.0;
  cfg.position_noise_m = 0.0;
  const CrowdResult r = simulate_crowd(scene, cfg, rng);
  EXPECT_GT(r.agents, 50u);
  EXPECT_LT(r.unroutable, r.agents / 10 + 1);
  const auto tracks = sdd_trajectories(r.rows, r.scale);
  std::size_t on_foot = 0, on_road = 0;
  double ped_speed = 0.0, bike_speed = 0.0;
  std::size_t ped_n = 0, bike_n = 0;
  for (const Trajectory& t : tracks) {
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      const TrackPoint& p = t.points[i];
      if (t.label == "Pedestrian") {
        ++on_foot;
        if (class_at(scene.map, p.x, p.y) == static_cast<std::uint8_t>(SemanticClass::kVehicleRoad))
          ++on_road;
      }
      if (i == 0) continue;
      const double v =
          std::hypot(p.x - t.points[i - 1].x, p.y - t.points[i - 1].y) / (p.t - t.points[i - 1].t);
      if (v < 0.3) continue;  // moving samples only
      if (t.label == "Pedestrian") {
        ped_speed += v;
        ++ped_n;
      } else if (t.label == "Biker") {
        bike_speed += v;
        ++bike_n;
      }
    }
  }
  ASSERT_GT(on_foot, 1000u);
  EXPECT_LT(static_cast<double>(on_road) / on_foot, 0.005) << on_road << " of " << on_foot;
  ASSERT_GT(ped_n, 100u);
  ASSERT_GT(bike_n, 20u);
  EXPECT_NEAR(ped_speed / ped_n, 1.3, 0.3);
  EXPECT_GT(bike_speed / bike_n, 2.0 * ped_speed / ped_n);
}

TEST(Crowd, AgentsStopAtPlacesSoTheStopPriorIsHighThere) {
  Rng rng(9);
  const CampusScene scene = generate_campus("plaza", {}, rng);
  CrowdConfig cfg = short_crowd();
  cfg.duration_s = 600.0;
  const CrowdResult r = simulate_crowd(scene, cfg, rng);
  const auto tracks = sdd_trajectories(r.rows, r.scale);
  const GroundTruthPriors gt =
      ground_truth_priors(tracks, scene.map.height, scene.map.width, scene.map.resolution);
  // Mean stop probability over visited sitting-area cells against visited plain walkway.
  double sit = 0.0, walk = 0.0;
  std::size_t sit_n = 0, walk_n = 0;
  for (std::size_t i = 0; i < gt.mask.size(); ++i) {
    if (gt.mask[i] == 0) continue;
    if (scene.map.cells[i] == static_cast<std::uint8_t>(SemanticClass::kSittingArea)) {
      sit += gt.stop.values[i];
      ++sit_n;
    } else if (scene.map.cells[i] == static_cast<std::uint8_t>(SemanticClass::kPedestrianArea)) {
      walk += gt.stop.values[i];
      ++walk_n;
    }
  }
  ASSERT_GT(sit_n, 0u);
  ASSERT_GT(walk_n, 0u);
  EXPECT_GT(sit / sit_n, 3.0 * walk / walk_n) << sit / sit_n << " vs " << walk / walk_n;
}
