#pragma once
// Test-only stand-in for the data branch's campus (no second generator in the product): a
// small map of vertical stripes of walkway (0), grass (3), building (5) and entrance (6)
// columns whose priors follow the classes: people walk at 1.3 m/s on walkways, stop at
// entrances, avoid buildings. A model can only fit it by reading the classes.
#include <random>
#include <vector>

#include "harc/semantic_prior/train.hpp"

namespace harc::semantic_prior::testing {

inline LabelledScene stripe_scene(int rows, int cols, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::uint8_t kinds[] = {0, 3, 5, 6};
  std::vector<std::uint8_t> column(static_cast<std::size_t>(cols));
  for (int c = 0; c < cols;) {
    const std::uint8_t k = kinds[rng() % 4];
    const int w = 2 + static_cast<int>(rng() % 5);
    for (int i = 0; i < w && c < cols; ++i, ++c) column[static_cast<std::size_t>(c)] = k;
  }
  LabelledScene s;
  s.map.height = rows;
  s.map.width = cols;
  s.priors.occupancy = s.priors.stop = s.priors.speed = FloatGrid(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::uint8_t k = column[static_cast<std::size_t>(c)];
      s.map.cells.push_back(k);
      s.priors.occupancy.at(r, c) = k == 0 ? 4.0f : k == 6 ? 2.0f : k == 3 ? 0.5f : 0.0f;
      s.priors.stop.at(r, c) = k == 6 ? 0.8f : 0.05f;
      s.priors.speed.at(r, c) = k == 0 ? 1.3f : k == 3 ? 0.6f : 0.0f;
      // Nobody walks through buildings: stop and speed are unknown there.
      s.priors.mask.push_back(k == 5 ? 0 : 1);
    }
  const double total = s.priors.occupancy.sum();
  for (float& v : s.priors.occupancy.values) v = static_cast<float>(v / total);
  return s;
}

/// A small ViT for tests: crop 16, patch 4, dim 16, one block.
inline ModelConfig tiny_vit(ModelKind kind = ModelKind::kVit) {
  ModelConfig c;
  c.kind = kind;
  c.crop = 16;
  c.patch = 4;
  c.dim = 16;
  c.depth = 1;
  c.heads = 2;
  c.decoder_depth = 1;
  return c;
}

inline ModelConfig tiny_fcn() {
  ModelConfig c;
  c.kind = ModelKind::kFcn;
  c.crop = 16;
  c.fcn_growth = 8;
  c.fcn_stem = 16;
  return c;
}

}  // namespace harc::semantic_prior::testing
