// Rng: the tracker's own small PRNG (xoshiro256**) and Gaussian samples (Marsaglia's polar method).
#pragma once

#include <cmath>
#include <cstdint>

namespace ssl::tracking {

// Why our own generator rather than std::mt19937_64 + std::normal_distribution: the standard
// leaves the distribution's algorithm to the library, so a seed gives different particles on
// libstdc++ and libc++; this one is fully specified here. Bit-for-bit reproducibility then
// rests only on std::log and std::sqrt: sqrt is correctly rounded everywhere (IEEE 754),
// log is not required to be, so two libms may differ in the last bit of a sample. On one
// platform (compiler, libm, flags) a seed always gives the same sequence.
//
// xoshiro256** (Blackman and Vigna, 2018): 256 bits of state, period 2^256 - 1, passes
// BigCrush; seeded through splitmix64 as its authors recommend, so any 64-bit seed (0
// included) gives a well-mixed state. Allocates nothing; a value type the filter owns.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) noexcept { reseed(seed); }

  void reseed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed;
    for (std::uint64_t& s : s_) s = splitmix64(x);
    has_spare_ = false;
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

  // Standard normal N(0, 1). The polar method needs one log and one sqrt per pair (no
  // trigonometry) and rejects ~21% of the uniform pairs; the second value of a pair is kept
  // for the next call.
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    double v = 0.0;
    double s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  static constexpr std::uint64_t splitmix64(std::uint64_t& x) noexcept {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace ssl::tracking
