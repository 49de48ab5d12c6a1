#pragma once
// The people of the synthetic campus: a multi-agent simulation over a CampusScene whose
// output is what the Stanford Drone Dataset would hold for it (sdd.hpp rows + scale).
//
// Agents — pedestrians, bikers, skaters, in configurable shares — appear over the scene's
// duration at a place (entrance, parking bay, sitting area, scene border), pick a destination
// place weighted by its popularity, and follow the cheapest route of a grid planner
// (Dijkstra, 8-connected) with per-type costs per metre of each class: walkways cheap, grass
// dear (a share of pedestrians cut across it at a lower cost), roads closed to people on foot
// except at intersection zones (crossings), buildings and obstacles closed, stairs closed to
// wheels. Speeds are drawn per agent by type (pedestrian ~1.35 m/s, skater ~2.8, biker ~4.2)
// and scaled by the class underfoot; agents slow down before and stop at their destination
// (a few seconds at an entrance or a car, tens of seconds to minutes on a bench, after which
// they walk on), wait at crossings with a probability, and now and then pause on the way.
// Positions carry a lateral offset per agent (people spread over a walkway) and tracking
// noise; under tree foliage rows are flagged occluded and generated (an annotator would have
// interpolated them); each track ends with two rows flagged lost.
//
// Deterministic for a given scene, config and Rng state.

#include <cstddef>
#include <vector>

#include "harc/semantic_prior/campus.hpp"
#include "harc/semantic_prior/sdd.hpp"

namespace harc::semantic_prior {

enum class AgentType : std::uint8_t { kPedestrian, kBiker, kSkater };
/// SDD's label: "Pedestrian", "Biker", "Skater".
const char* sdd_label(AgentType type);

struct CrowdConfig {
  double duration_s = 900.0;        ///< scene length
  double agents_per_minute = 24.0;  ///< arrivals
  double biker_share = 0.2;
  double skater_share = 0.08;
  double shortcut_share = 0.25;  ///< pedestrians who cut across grass
  double fps = 30.0;             ///< the "video" frame rate
  int frame_stride = 10;         ///< annotate every Nth frame (3 Hz at 30 fps)
  double video_metres_per_pixel = 0.1;
  double position_noise_m = 0.05;  ///< tracking noise, σ
};

struct CrowdResult {
  std::vector<SddRow> rows;
  SddScale scale;
  std::size_t agents = 0;
  std::size_t unroutable = 0;  ///< agents dropped: no route between their places
};

/// @throws InvalidArgument for config values out of range or a scene without places.
CrowdResult simulate_crowd(const CampusScene& scene, const CrowdConfig& config, Rng& rng);

}  // namespace harc::semantic_prior
