// skeleton_evaluate: every method on the held-out test subjects, one table (thesis Table 5.1
// layout plus horizon points, best-of-K, top-hypothesis rate and inference time).
// The constant-velocity span is chosen on the validation subjects, not on the test subjects.
//   skeleton_evaluate --gmm models/gmm_default.bin --dct-mlp models/dct_mlp_default.pt [--every 3]
#include <fstream>
#include <iostream>
#include <limits>

#include "cli.hpp"
#include "harc/skeleton/evaluation.hpp"
#include "harc/skeleton/forecaster_factory.hpp"

using namespace harc::skeleton;

static int run(const cli::Args& a) {
  a.only(std::string("gmm,dct-mlp,every,out,threads,stride,") + cli::kDataOptions);
  if (a.has("help")) {
    std::cout << "usage: skeleton_evaluate [--gmm FILE] [--dct-mlp FILE] [--every 3] [--out "
                 "table.md] [--threads 1] [data options]\n";
    return 0;
  }
  const Split split = cli::load_split(a);
  const int stride = a.integer("stride", 1), every = a.integer("every", 3);
  const Dataset val = make_dataset(split.val.empty() ? split.train : split.val, 6);
  const Dataset test = make_dataset(split.test, stride);
  // good-faith tuning of the constant-velocity baseline on validation data
  int best_span = 1;
  double best = std::numeric_limits<double>::infinity();
  for (int span : {1, 2, 3, 5, 8, 11}) {
    const double e = evaluate(ConstantVelocity(span), val).mean_mm;
    std::cout << "constant velocity span " << span << ": validation MPJPE " << e << " mm\n";
    if (e < best) best = e, best_span = span;
  }
  std::vector<MethodSummary> rows;
  rows.push_back(evaluate(ZeroVelocity(), test, every));
  rows.push_back(evaluate(ConstantVelocity(best_span), test, every));
  rows.back().method += " (span " + std::to_string(best_span) + ")";
  if (a.has("gmm"))
    rows.push_back(evaluate(*make_forecaster("gmm", a.str("gmm", "")), test, every));
  if (a.has("dct-mlp"))
    rows.push_back(evaluate(
        *make_forecaster("dct_mlp", a.str("dct-mlp", ""), a.integer("threads", 1)), test, every));
  const std::string table = format_table(rows);
  std::cout << "\ntest subjects: " << split.test.size() << " sequences, every " << every
            << "th window\n"
            << table;
  for (const auto& r : rows)
    if (r.method == "gmm" || r.method == "dct_mlp")
      std::cout << r.method << " / constant velocity MPJPE ratio: " << r.mean_mm / rows[1].mean_mm
                << "\n";
  if (a.has("out")) std::ofstream(a.str("out", "")) << table;
  return 0;
}

int main(int argc, char** argv) { return cli::guarded(run, argc, argv); }
