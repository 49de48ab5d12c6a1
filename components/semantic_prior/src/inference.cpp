#include "harc/semantic_prior/inference.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cstddef>

#include "harc/semantic_prior/classes.hpp"

namespace harc::semantic_prior {

std::vector<int> crop_origins(int size, int crop, int stride) {
  HARC_THROW_UNLESS(size >= 1 && crop >= 1, size, crop);
  HARC_THROW_UNLESS(stride >= 1 && stride <= crop, stride, crop);
  if (size <= crop) return {0};
  std::vector<int> origins;
  for (int o = 0; o + crop < size; o += stride) origins.push_back(o);
  origins.push_back(size - crop);
  return origins;
}

void extract_crop(const SemanticMap& map, int row0, int col0, int crop, std::uint8_t* out) {
  for (int r = 0; r < crop; ++r) {
    const int mr = std::clamp(row0 + r, 0, map.height - 1);
    const std::uint8_t* row = map.cells.data() + static_cast<std::size_t>(mr) * map.width;
    for (int c = 0; c < crop; ++c) out[r * crop + c] = row[std::clamp(col0 + c, 0, map.width - 1)];
  }
}

PriorMaps predict_map(const SemanticMap& map, const CropPredictor& predict,
                      const InferenceConfig& cfg) {
  validate(map);
  HARC_THROW_UNLESS(cfg.batch >= 1, cfg.batch);
  const int crop = cfg.crop;
  const std::vector<int> rows = crop_origins(map.height, crop, cfg.stride);
  const std::vector<int> cols = crop_origins(map.width, crop, cfg.stride);
  struct Origin {
    int r, c;
  };
  std::vector<Origin> origins;
  for (int r : rows)
    for (int c : cols) origins.push_back({r, c});

  const std::size_t cells = static_cast<std::size_t>(map.height) * map.width;
  const std::size_t crop_px = static_cast<std::size_t>(crop) * crop;
  std::vector<double> occ(cells, 0.0), stop(cells, 0.0), speed(cells, 0.0), count(cells, 0.0);
  CropBatch batch;
  batch.crop = crop;
  for (std::size_t b = 0; b < origins.size(); b += static_cast<std::size_t>(cfg.batch)) {
    const std::size_t e = std::min(origins.size(), b + static_cast<std::size_t>(cfg.batch));
    batch.n = static_cast<int>(e - b);
    batch.labels.resize(static_cast<std::size_t>(batch.n) * crop_px);
    for (std::size_t i = b; i < e; ++i)
      extract_crop(map, origins[i].r, origins[i].c, crop, batch.labels.data() + (i - b) * crop_px);
    const PriorCrops out = predict(batch);
    HARC_THROW_UNLESS(out.n == batch.n && out.crop == crop, out.n, batch.n, out.crop, crop);
    const std::size_t want = static_cast<std::size_t>(batch.n) * crop_px;
    HARC_THROW_UNLESS(
        out.occupancy.size() == want && out.stop.size() == want && out.speed.size() == want,
        out.occupancy.size(), out.stop.size(), out.speed.size(), want);
    for (std::size_t i = b; i < e; ++i) {
      const std::size_t base = (i - b) * crop_px;
      // Only the part of a (padded) crop that lies on the map counts.
      const int r_end = std::min(crop, map.height - origins[i].r);
      const int c_end = std::min(crop, map.width - origins[i].c);
      for (int r = 0; r < r_end; ++r) {
        const std::size_t cell0 =
            static_cast<std::size_t>(origins[i].r + r) * map.width + origins[i].c;
        const std::size_t px0 = base + static_cast<std::size_t>(r) * crop;
        for (int c = 0; c < c_end; ++c) {
          occ[cell0 + c] += out.occupancy[px0 + c];
          stop[cell0 + c] += out.stop[px0 + c];
          speed[cell0 + c] += out.speed[px0 + c];
          count[cell0 + c] += 1.0;
        }
      }
    }
  }
  PriorMaps maps{FloatGrid(map.height, map.width), FloatGrid(map.height, map.width),
                 FloatGrid(map.height, map.width)};
  double occ_sum = 0.0;
  for (std::size_t i = 0; i < cells; ++i) {
    HARC_ASSERT(count[i] > 0.0);  // crop_origins covers every pixel
    occ[i] /= count[i];
    occ_sum += occ[i];
    maps.stop.values[i] = static_cast<float>(stop[i] / count[i]);
    maps.speed.values[i] = static_cast<float>(speed[i] / count[i]);
  }
  // A model's softmax is never all zero; a stand-in predictor may be: then a uniform map.
  for (std::size_t i = 0; i < cells; ++i)
    maps.occupancy.values[i] = static_cast<float>(occ_sum > 0.0 ? occ[i] / occ_sum : 1.0 / cells);
  return maps;
}

namespace {

PriorMaps predict_with_model(const SemanticMap& map, const PriorModel& model, InferenceConfig cfg,
                             const std::atomic<bool>* abandon) {
  cfg.crop = model.config().crop;
  const CropPredictor predict = [&model, abandon](const CropBatch& crops) {
    if (abandon != nullptr && abandon->load()) throw InferenceAbandoned();
    return model.predict(crops);
  };
  if (model.config().classes == kNumBaselineClasses) {
    SemanticMap folded = map;
    folded.cells = to_nine_classes(map.cells);
    return predict_map(folded, predict, cfg);
  }
  return predict_map(map, predict, cfg);
}

}  // namespace

InferenceAbandoned::~InferenceAbandoned() = default;

PriorMaps predict_map(const SemanticMap& map, const PriorModel& model, InferenceConfig cfg) {
  return predict_with_model(map, model, cfg, nullptr);
}

PriorMaps predict_map(const SemanticMap& map, const PriorModel& model, InferenceConfig cfg,
                      const std::atomic<bool>& abandon) {
  return predict_with_model(map, model, cfg, &abandon);
}

}  // namespace harc::semantic_prior
