#pragma once
// The seeded generator every part of the synthetic campus draws from: SplitMix64 with its
// own uniform and normal draws, so that a seed gives the same scenes with any standard
// library (std:: distributions are implementation-defined).

#include <cstdint>

namespace harc::semantic_prior {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  /// The next 64 random bits (SplitMix64, Steele et al. 2014).
  std::uint64_t next();
  /// Uniform in [lo, hi).
  double uniform(double lo = 0.0, double hi = 1.0);
  /// Uniform integer in [lo, hi] (hi ≥ lo).
  int integer(int lo, int hi);
  bool chance(double p) { return uniform() < p; }
  /// Normal(mean, sd) by Box–Muller.
  double normal(double mean, double sd);
  /// A generator for a sub-task, independent of what this one draws next.
  Rng fork(std::uint64_t salt);

 private:
  std::uint64_t state_;
};

}  // namespace harc::semantic_prior
