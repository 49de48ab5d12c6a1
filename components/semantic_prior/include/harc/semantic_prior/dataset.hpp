#pragma once
// A data set on disk: one folder per scene, the same for a synthetic campus scene and for a
// Stanford Drone Dataset scene a user brings (docs/semantic_prior.md, "Data set layout"):
//
//   <scene>/map.yaml, map.png           the semantic map (semantic_map.hpp)
//   <scene>/annotations.txt, scale.yaml the tracks (sdd.hpp)
//   <scene>/occupancy.npy, stop.npy, speed.npy, mask.npy   ground-truth priors, float32 H × W
//                                                           (mask 1 = data, 0 = none)
//   <scene>/occupancy.png, stop.png, speed.png, preview.png heatmaps over the map, the map
//
// and an `index.yaml` at the top listing the scenes with their layout group (the unit of
// leave-one-layout-out) and the unlabelled maps for pre-training:
//
//   scenes:
//     - {name: scene_000, layout: quad, dir: scene_000}
//   unlabelled: [unlabelled/map_00000.yaml, ...]

#include <string>
#include <vector>

#include "harc/semantic_prior/ground_truth.hpp"
#include "harc/semantic_prior/sdd.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {

struct ScenePriors {
  FloatGrid occupancy;
  FloatGrid stop;
  FloatGrid speed;
  std::vector<std::uint8_t> mask;
};

/// Writes the four .npy layers and the heatmaps (and the map preview) into `dir`.
void write_scene_priors(const std::string& dir, const GroundTruthPriors& priors,
                        const SemanticMap& map);
/// Reads the four .npy layers of a scene folder. @throws FormatError/IoError (npy.hpp),
/// ConfigError when the layers' shapes differ from each other or a mask value is not 0/1.
ScenePriors read_scene_priors(const std::string& dir);

/// The priors of a scene folder computed from its map.yaml, annotations.txt and scale.yaml.
/// @throws ConfigError naming the file for anything malformed.
GroundTruthPriors priors_from_annotations(const std::string& dir, const SddTrackOptions& tracks,
                                          const GroundTruthConfig& config);

struct SceneEntry {
  std::string name;
  std::string layout;
  std::string dir;  ///< relative to the index file's folder
};

struct DatasetIndex {
  std::vector<SceneEntry> scenes;
  std::vector<std::string> unlabelled;  ///< map YAML files, relative to the index's folder
};

void write_dataset_index(const std::string& path, const DatasetIndex& index);
/// @throws ConfigError "file:line:col: key: why".
DatasetIndex read_dataset_index(const std::string& path);

}  // namespace harc::semantic_prior
