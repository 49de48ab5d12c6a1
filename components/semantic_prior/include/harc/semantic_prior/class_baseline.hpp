#pragma once
// The floor every learned prior must beat: a per-class lookup. Fitted on training scenes, it
// predicts for each cell the mean value its class had there (occupancy per cell, stop and
// speed over the cells with data), smoothed like the ground truth; no context, no layout. A
// model that does not beat it has not learnt more than "people walk on walkways".

#include <array>
#include <vector>

#include "harc/semantic_prior/classes.hpp"
#include "harc/semantic_prior/dataset.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {

struct LabelledScene {
  SemanticMap map;
  ScenePriors priors;
};

class ClassMeanBaseline {
 public:
  /// Fits per-class means over `scenes` (each scene weighted equally; a class absent from
  /// every scene predicts the overall mean). @throws InvalidArgument for no scenes or priors
  /// whose size differs from their map.
  static ClassMeanBaseline fit(const std::vector<const LabelledScene*>& scenes);

  /// The three layers for `map`: class values smoothed by `sigma_m` (m), occupancy
  /// normalised to sum 1.
  ScenePriors predict(const SemanticMap& map, double sigma_m = 0.8) const;

  /// Mean occupancy per cell of each class, relative to a uniform map (1 = average).
  const std::array<double, kNumClasses>& occupancy_ratio() const { return occupancy_; }
  const std::array<double, kNumClasses>& stop() const { return stop_; }
  const std::array<double, kNumClasses>& speed() const { return speed_; }

 private:
  std::array<double, kNumClasses> occupancy_{};
  std::array<double, kNumClasses> stop_{};
  std::array<double, kNumClasses> speed_{};
};

}  // namespace harc::semantic_prior
