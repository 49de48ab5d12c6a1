// skeleton_generate: writes the synthetic operator data set as .hsk files, one per session.
//   skeleton_generate --out DIR [--preset thesis|workcell --seed 7 --subjects 32 --sessions 2
//                     --seconds 90]
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "harc/skeleton/sequence_io.hpp"

using namespace harc::skeleton;

static int run(const cli::Args& a) {
  a.only("out,preset,seed,subjects,sessions,seconds");
  if (!a.has("out") || a.has("help")) {
    std::cout << "usage: skeleton_generate --out DIR [--preset thesis|workcell --seed 7 "
                 "--subjects 32 --sessions 2 --seconds 90]\n";
    return a.has("help") ? 0 : 2;
  }
  const GeneratorConfig g = cli::generator_config(a);
  const std::filesystem::path dir = a.str("out", "");
  std::filesystem::create_directories(dir);
  int n = 0;
  for (int s = 0; s < g.subjects; ++s) {
    const SubjectProfile p = sample_subject(g, s);
    for (int k = 0; k < g.sessions; ++k) {
      const Sequence seq = generate_session(g, p, k);
      write_hsk_file((dir / (seq.subject + "_" + std::to_string(k) + ".hsk")).string(), seq);
      ++n;
    }
  }
  std::cout << "wrote " << n << " sequences to " << dir.string() << "\n";
  return 0;
}

int main(int argc, char** argv) { return cli::guarded(run, argc, argv); }
