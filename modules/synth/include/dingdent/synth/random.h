#pragma once
// The synthesizer's one source of randomness. Every distribution is written out here
// (std::normal_distribution and friends differ between standard libraries), so a seed
// gives the same scan with any compiler.
#include <cstdint>
#include <random>

namespace dingdent::synth {

class Random {
public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n) (n below 2^53).
  std::uint64_t index(std::uint64_t n);
  bool chance(double p) { return uniform() < p; }
  // Standard normal by the Box-Muller transform (the second value of each pair is kept).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  // A new, independent stream: for parts of a scene that must not shift when another part
  // draws more or fewer numbers.
  Random fork(std::uint64_t salt);

private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace dingdent::synth
