#include "harc/semantic_prior/dataset.hpp"

#include <harc/base/error.hpp>
#include <harc/base/yaml.hpp>

#include <filesystem>
#include <fstream>
#include <utility>

#include "harc/semantic_prior/heatmap.hpp"
#include "harc/semantic_prior/npy.hpp"

namespace harc::semantic_prior {
namespace {

std::string in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

void write_scene_priors(const std::string& dir, const GroundTruthPriors& priors,
                        const SemanticMap& map) {
  write_npy(in(dir, "occupancy.npy"), priors.occupancy);
  write_npy(in(dir, "stop.npy"), priors.stop);
  write_npy(in(dir, "speed.npy"), priors.speed);
  FloatGrid mask(priors.occupancy.height, priors.occupancy.width);
  for (std::size_t i = 0; i < mask.size(); ++i) mask.values[i] = priors.mask[i] != 0 ? 1.0F : 0.0F;
  write_npy(in(dir, "mask.npy"), mask);
  write_heatmap_png(in(dir, "occupancy.png"), priors.occupancy, map);
  HeatmapOptions unit;
  unit.max_value = 1.0F;
  write_heatmap_png(in(dir, "stop.png"), priors.stop, map, priors.mask, unit);
  write_heatmap_png(in(dir, "speed.png"), priors.speed, map, priors.mask);
  write_map_preview_png(in(dir, "preview.png"), map);
}

ScenePriors read_scene_priors(const std::string& dir) {
  ScenePriors p;
  p.occupancy = read_npy(in(dir, "occupancy.npy"));
  p.stop = read_npy(in(dir, "stop.npy"));
  p.speed = read_npy(in(dir, "speed.npy"));
  const FloatGrid mask = read_npy(in(dir, "mask.npy"));
  for (const FloatGrid* g : {&std::as_const(p.stop), &std::as_const(p.speed), &mask}) {
    if (g->height != p.occupancy.height || g->width != p.occupancy.width) {
      throw ConfigError(str(dir, ": prior layers of different shapes (", p.occupancy.height, "x",
                            p.occupancy.width, " and ", g->height, "x", g->width, ")"));
    }
  }
  p.mask.resize(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const float v = mask.values[i];
    if (v != 0.0F && v != 1.0F) {
      throw ConfigError(str(in(dir, "mask.npy"), ": cell (row ", i / mask.width, ", col ",
                            i % mask.width, ") is ", v, "; a mask holds 0 or 1"));
    }
    p.mask[i] = v != 0.0F ? 1 : 0;
  }
  return p;
}

GroundTruthPriors priors_from_annotations(const std::string& dir, const SddTrackOptions& tracks,
                                          const GroundTruthConfig& config) {
  const SemanticMap map = read_semantic_map(in(dir, "map.yaml"));
  const SddScale scale = read_sdd_scale(in(dir, "scale.yaml"));
  const std::string annotations = in(dir, "annotations.txt");
  const auto rows = read_sdd_annotations(annotations);
  const auto trajectories = sdd_trajectories(rows, scale, tracks, annotations);
  return ground_truth_priors(trajectories, map.height, map.width, map.resolution, config);
}

void write_dataset_index(const std::string& path, const DatasetIndex& index) {
  std::ofstream out(path, std::ios::trunc);
  out << (index.scenes.empty() ? "scenes: []\n" : "scenes:\n");
  for (const SceneEntry& s : index.scenes) {
    out << "  - {name: " << s.name << ", layout: " << s.layout << ", dir: " << s.dir << "}\n";
  }
  out << (index.unlabelled.empty() ? "unlabelled: []\n" : "unlabelled:\n");
  for (const std::string& u : index.unlabelled) out << "  - " << u << "\n";
  out.close();
  if (!out) throw IoError(str(path, ": cannot write the data set index"));
}

DatasetIndex read_dataset_index(const std::string& path) {
  const yaml::Node root = yaml::load_file(path);
  root.expect_map("{scenes: [{name: s, layout: quad, dir: s}], unlabelled: []}");
  root.allow_keys({"scenes", "unlabelled"});
  DatasetIndex index;
  const yaml::Node scenes = root.at("scenes");
  scenes.expect_sequence();
  for (const yaml::Node& s : scenes.items()) {
    s.expect_map("{name: s, layout: quad, dir: s}");
    s.allow_keys({"name", "layout", "dir"});
    index.scenes.push_back(
        {s.at("name").as_string(), s.at("layout").as_string(), s.at("dir").as_string()});
  }
  if (const auto u = root.find("unlabelled")) {
    u->expect_sequence();
    for (const yaml::Node& n : u->items()) index.unlabelled.push_back(n.as_string());
  }
  return index;
}

}  // namespace harc::semantic_prior
