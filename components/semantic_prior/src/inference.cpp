#include "harc/semantic_prior/inference.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <exception>
#include <thread>
#include <utility>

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

namespace {

struct Origin {
  int r, c;
};

// What one predicted crop stands for: the crop at origins[first], added at that origin, or,
// for a crop of one class throughout, at every origin of that class's uniform crops.
struct CropJob {
  std::size_t first;
  int uniform_class;  // -1: this origin only
};

// The class every pixel of the (border-padded) crop at (row0, col0) holds, or -1.
int uniform_class_of(const SemanticMap& map, int row0, int col0, int crop) {
  const std::uint8_t first =
      map.at(std::clamp(row0, 0, map.height - 1), std::clamp(col0, 0, map.width - 1));
  for (int r = 0; r < crop; ++r) {
    const int mr = std::clamp(row0 + r, 0, map.height - 1);
    const std::uint8_t* row = map.cells.data() + static_cast<std::size_t>(mr) * map.width;
    const int c0 = std::max(col0, 0), c1 = std::min(col0 + crop, map.width);
    if (std::any_of(row + c0, row + c1, [first](std::uint8_t v) { return v != first; })) return -1;
  }
  return first;
}

// Per-worker sums of each prior over the crops covering a cell.
struct Sums {
  std::vector<double> occ, stop, speed;
  explicit Sums(std::size_t cells) : occ(cells, 0.0), stop(cells, 0.0), speed(cells, 0.0) {}
};

class MapAccumulator {
 public:
  MapAccumulator(const SemanticMap& map, const CropPredictor& predict, const InferenceConfig& cfg,
                 std::vector<Origin> origins)
      : map_(map), predict_(predict), cfg_(cfg), origins_(std::move(origins)) {
    std::vector<std::size_t> first_uniform(kNumClasses, kNone);
    for (std::size_t i = 0; i < origins_.size(); ++i) {
      const int u = cfg_.share_uniform_crops
                        ? uniform_class_of(map_, origins_[i].r, origins_[i].c, cfg_.crop)
                        : -1;
      if (u < 0) {
        jobs_.push_back({i, -1});
        continue;
      }
      if (first_uniform[u] == kNone) {
        first_uniform[u] = i;
        jobs_.push_back({i, u});
      }
      uniform_origins_[u].push_back(i);
    }
  }

  std::size_t predicted_crops() const { return jobs_.size(); }

  // Predicts jobs [begin, end) in batches, adding each answer into `sums`; stops early once
  // `failed` is set by another worker.
  void run(std::size_t begin, std::size_t end, Sums& sums, const std::atomic<bool>& failed) const {
    const int crop = cfg_.crop;
    const std::size_t crop_px = static_cast<std::size_t>(crop) * crop;
    CropBatch batch;
    batch.crop = crop;
    for (std::size_t b = begin; b < end && !failed.load();
         b += static_cast<std::size_t>(cfg_.batch)) {
      const std::size_t e = std::min(end, b + static_cast<std::size_t>(cfg_.batch));
      batch.n = static_cast<int>(e - b);
      batch.labels.resize(static_cast<std::size_t>(batch.n) * crop_px);
      for (std::size_t j = b; j < e; ++j) {
        const Origin& o = origins_[jobs_[j].first];
        extract_crop(map_, o.r, o.c, crop, batch.labels.data() + (j - b) * crop_px);
      }
      const PriorCrops out = predict_(batch);
      HARC_THROW_UNLESS(out.n == batch.n && out.crop == crop, out.n, batch.n, out.crop, crop);
      const std::size_t want = static_cast<std::size_t>(batch.n) * crop_px;
      HARC_THROW_UNLESS(
          out.occupancy.size() == want && out.stop.size() == want && out.speed.size() == want,
          out.occupancy.size(), out.stop.size(), out.speed.size(), want);
      for (std::size_t j = b; j < e; ++j) {
        const std::size_t px = (j - b) * crop_px;
        if (jobs_[j].uniform_class < 0) {
          add(out, px, origins_[jobs_[j].first], sums);
          continue;
        }
        for (std::size_t i : uniform_origins_[static_cast<std::size_t>(jobs_[j].uniform_class)])
          add(out, px, origins_[i], sums);
      }
    }
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  // Adds the on-map part of a (padded) crop's answer, starting at pixel `px0` of `out`.
  void add(const PriorCrops& out, std::size_t px0, const Origin& o, Sums& sums) const {
    const int r_end = std::min(cfg_.crop, map_.height - o.r);
    const int c_end = std::min(cfg_.crop, map_.width - o.c);
    for (int r = 0; r < r_end; ++r) {
      const std::size_t cell0 = static_cast<std::size_t>(o.r + r) * map_.width + o.c;
      const std::size_t px = px0 + static_cast<std::size_t>(r) * cfg_.crop;
      for (int c = 0; c < c_end; ++c) {
        sums.occ[cell0 + c] += out.occupancy[px + c];
        sums.stop[cell0 + c] += out.stop[px + c];
        sums.speed[cell0 + c] += out.speed[px + c];
      }
    }
  }

  const SemanticMap& map_;
  const CropPredictor& predict_;
  const InferenceConfig& cfg_;
  std::vector<Origin> origins_;
  std::vector<CropJob> jobs_;
  std::array<std::vector<std::size_t>, kNumClasses> uniform_origins_;
};

}  // namespace

PriorMaps predict_map(const SemanticMap& map, const CropPredictor& predict,
                      const InferenceConfig& cfg) {
  validate(map);
  HARC_THROW_UNLESS(cfg.batch >= 1, cfg.batch);
  HARC_THROW_UNLESS(cfg.workers >= 1 && cfg.workers <= kMaxInferenceWorkers, cfg.workers);
  const int crop = cfg.crop;
  const std::vector<int> rows = crop_origins(map.height, crop, cfg.stride);
  const std::vector<int> cols = crop_origins(map.width, crop, cfg.stride);
  std::vector<Origin> origins;
  for (int r : rows)
    for (int c : cols) origins.push_back({r, c});

  const std::size_t cells = static_cast<std::size_t>(map.height) * map.width;
  std::vector<double> count(cells, 0.0);
  for (const Origin& o : origins)
    for (int r = 0; r < std::min(crop, map.height - o.r); ++r)
      for (int c = 0; c < std::min(crop, map.width - o.c); ++c)
        count[static_cast<std::size_t>(o.r + r) * map.width + o.c + c] += 1.0;

  const MapAccumulator acc(map, predict, cfg, std::move(origins));
  const std::size_t jobs = acc.predicted_crops();
  const std::size_t workers =
      std::clamp<std::size_t>(static_cast<std::size_t>(cfg.workers), 1, jobs);
  std::vector<Sums> sums(workers, Sums(cells));
  std::vector<std::exception_ptr> errors(workers);
  std::atomic<bool> failed{false};
  auto work = [&](std::size_t w) {
    try {
      acc.run(jobs * w / workers, jobs * (w + 1) / workers, sums[w], failed);
    } catch (...) {
      errors[w] = std::current_exception();
      failed = true;
    }
  };
  {
    std::vector<std::thread> threads;
    for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work, w);
    work(0);
    for (auto& t : threads) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  for (std::size_t w = 1; w < workers; ++w)
    for (std::size_t i = 0; i < cells; ++i) {
      sums[0].occ[i] += sums[w].occ[i];
      sums[0].stop[i] += sums[w].stop[i];
      sums[0].speed[i] += sums[w].speed[i];
    }

  PriorMaps maps{FloatGrid(map.height, map.width), FloatGrid(map.height, map.width),
                 FloatGrid(map.height, map.width)};
  std::vector<double>& occ = sums[0].occ;
  double occ_sum = 0.0;
  for (std::size_t i = 0; i < cells; ++i) {
    HARC_ASSERT(count[i] > 0.0);  // crop_origins covers every pixel
    occ[i] /= count[i];
    occ_sum += occ[i];
    maps.stop.values[i] = static_cast<float>(sums[0].stop[i] / count[i]);
    maps.speed.values[i] = static_cast<float>(sums[0].speed[i] / count[i]);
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
