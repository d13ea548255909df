// Seeded pseudo-random numbers for the simulator: xoshiro256** streams and Gaussian draws.
#pragma once

#include <cstdint>

#include "base/xoshiro256.hpp"

namespace ssl::sim {

// A seed for stream `stream` of a run seeded with `seed` (SplitMix64 of both), so every
// noise source (each sensor, the gusts, the sway, each camera frame) has its own independent
// stream and adding a source does not shift the others.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

// base's Xoshiro256 (xoshiro256**): the same sequence on every platform and standard library
// (std::normal_distribution is not specified bit for bit), which is what "deterministic for a
// seed" needs; the Gaussian draws below are specified here for the same reason.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t next();
  // Uniform in [0, 1), 53 bits.
  double uniform();
  // Standard normal (Marsaglia polar method; the second value of each pair is kept).
  double gaussian();
  // Approximately standard normal from a single 64-bit draw: the sum of four 16-bit uniforms
  // (Irwin-Hall), centred and scaled to unit variance. Bounded at +-3.46 sigma; ~20x cheaper
  // than gaussian(), for per-pixel image noise where the tails do not matter.
  float gaussianFast();

 private:
  Xoshiro256 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace ssl::sim
