// Xoshiro256: the project's one pseudo-random engine (xoshiro256**, seeded through
// SplitMix64), shared by the tracker (tracking::Rng) and the simulator (sim::Rng), which add
// their own Gaussian draws on top.
#pragma once

#include <cstdint>

namespace ssl {

// Why our own engine rather than std::mt19937_64: the distributions of <random> are not
// specified bit for bit, so a seed gives different particles and different simulated worlds
// on libstdc++ and libc++; this engine and the draws built on it are fully specified here.
//
// xoshiro256** (Blackman and Vigna, 2018): 256 bits of state, period 2^256 - 1, passes
// BigCrush; seeded through splitmix64 as its authors recommend, so any 64-bit seed (0
// included) gives a well-mixed state. A value type; allocates nothing.
class Xoshiro256 {
 public:
  explicit Xoshiro256(std::uint64_t seed = 0) noexcept { reseed(seed); }

  void reseed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed;
    for (std::uint64_t& s : s_) s = splitmix64(x);
  }

  // Next raw 64-bit output.
  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1): the top 53 bits, so every value is an exact multiple of 2^-53.
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // SplitMix64 (Steele, Lea and Flood, 2014): advances `state` and returns its next output.
  static constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }

  std::uint64_t s_[4]{};
};

}  // namespace ssl
