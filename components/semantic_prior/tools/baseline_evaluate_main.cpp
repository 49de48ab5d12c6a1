// semantic_baseline_evaluate: leave-one-layout-out evaluation of the two non-learned
// references — a uniform prior and the per-class lookup (class_baseline.hpp) — over a data
// set, printed in the thesis's Table 3.7 layout (mean ± std over held-out scenes) for
// occupancy, stops and speeds. What any learned model is measured against.
//
//   semantic_baseline_evaluate --data DIR [--emd-bins 24]
//
// Exit status 2 for a bad command line or a malformed data set file.

#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>
#include <harc/base/yaml.hpp>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "harc/semantic_prior/class_baseline.hpp"
#include "harc/semantic_prior/evaluation.hpp"

namespace sp = harc::semantic_prior;

namespace {

constexpr const char* kUsage =
    "usage: semantic_baseline_evaluate --data DIR [--emd-bins N]\n"
    "  --data DIR     a data set folder with index.yaml (semantic_campus_generate --out DIR)\n"
    "  --emd-bins N   EMD signature bins a side, 1..256 (default 24)\n";

int run(int argc, char** argv) {
  std::string data;
  sp::EmdOptions emd;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc) throw harc::UsageError("unknown argument or missing value: '" + a + "'");
    const std::string v = argv[++i];
    if (a == "--data") {
      data = v;
    } else if (a == "--emd-bins") {
      const auto n = harc::yaml::parse_int(v);
      if (!n || *n < 1 || *n > 256)
        throw harc::UsageError("--emd-bins '" + v + "' is not in 1..256");
      emd.max_bins_side = static_cast<int>(*n);
    } else {
      throw harc::UsageError("unknown argument '" + a + "'");
    }
  }
  if (data.empty()) throw harc::UsageError("--data DIR is required");
  const std::filesystem::path root(data);
  const sp::DatasetIndex index = sp::read_dataset_index((root / "index.yaml").string());
  std::vector<sp::LabelledScene> scenes;
  std::vector<std::string> layouts;
  for (const sp::SceneEntry& e : index.scenes) {
    const std::string dir = (root / e.dir).string();
    scenes.push_back({sp::read_semantic_map(dir + "/map.yaml"), sp::read_scene_priors(dir)});
    layouts.push_back(e.layout);
  }
  sp::ResultsTable table;
  for (const sp::Fold& fold : sp::leave_one_group_out(layouts)) {
    std::vector<const sp::LabelledScene*> train;
    for (std::size_t i : fold.train) train.push_back(&scenes[i]);
    for (std::size_t i : fold.validation) train.push_back(&scenes[i]);
    const sp::ClassMeanBaseline baseline = sp::ClassMeanBaseline::fit(train);
    for (std::size_t i : fold.test) {
      const sp::LabelledScene& s = scenes[i];
      const double res = s.map.resolution;
      const sp::ScenePriors lookup = baseline.predict(s.map);
      const sp::FloatGrid flat(s.map.height, s.map.width, 1.0F);
      const std::string& name = index.scenes[i].name;
      table.add("occupancy", "uniform", name,
                sp::evaluate_prior(s.priors.occupancy, flat, res, {}, emd));
      table.add("occupancy", "class lookup", name,
                sp::evaluate_prior(s.priors.occupancy, lookup.occupancy, res, {}, emd));
      table.add("stop", "uniform", name,
                sp::evaluate_prior(s.priors.stop, flat, res, s.priors.mask, emd));
      table.add("stop", "class lookup", name,
                sp::evaluate_prior(s.priors.stop, lookup.stop, res, s.priors.mask, emd));
      table.add("speed", "uniform", name,
                sp::evaluate_prior(s.priors.speed, flat, res, s.priors.mask, emd));
      table.add("speed", "class lookup", name,
                sp::evaluate_prior(s.priors.speed, lookup.speed, res, s.priors.mask, emd));
    }
    std::cerr << "fold " << fold.held_out << ": " << fold.test.size() << " test scenes\n";
  }
  std::cout << "leave-one-layout-out over " << scenes.size()
            << " scenes, EMD at <= " << emd.max_bins_side << " bins a side\n";
  for (const std::string& layer : table.layers()) {
    std::cout << "\n" << layer << "\n\n" << table.markdown(layer);
    std::cout << std::fixed << std::setprecision(1) << "class lookup vs uniform: KL "
              << 100.0 * table.improvement(layer, "uniform", "class lookup", "kl") << " %, EMD "
              << 100.0 * table.improvement(layer, "uniform", "class lookup", "emd")
              << " % better\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return harc::run_tool("semantic_baseline_evaluate", kUsage, [&] { return run(argc, argv); });
}
