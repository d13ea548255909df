// Rng: the tracker's own small PRNG (xoshiro256**) and Gaussian samples (ziggurat).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace ssl::tracking {

// Why our own generator rather than std::mt19937_64 + std::normal_distribution: the standard
// leaves the distribution's algorithm to the library, so a seed gives different particles on
// libstdc++ and libc++; this one is fully specified here. Bit-for-bit reproducibility then
// rests only on std::exp, std::log and std::sqrt (the ziggurat's tables and its rare slow
// path): sqrt is correctly rounded everywhere (IEEE 754), exp and log are not required to
// be, so two libms may differ in the last bit of a sample. On one platform (compiler, libm,
// flags) a seed always gives the same sequence.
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

  // Standard normal N(0, 1), exact, by Marsaglia and Tsang's ziggurat (J. Stat. Softw. 5(8),
  // 2000) with 128 layers: ~99% of the draws cost one 64-bit output, a compare and a multiply;
  // the rest fall back to exp()/log() (the wedges and the tail beyond r = 3.4426). Unlike
  // the original, the layer index (low 7 bits) and the value (high 32 bits) come from
  // disjoint bits of the output, which removes its known correlation between them.
  double normal() noexcept {
    const ZigguratTables& z = tables();
    for (;;) {
      const std::uint64_t u = next();
      const auto iz = static_cast<std::size_t>(u & 127U);
      const auto hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(u >> 32));
      const double x = static_cast<double>(hz) * z.w[iz];
      if (static_cast<std::uint32_t>(hz < 0 ? -static_cast<std::int64_t>(hz) : hz) < z.k[iz]) {
        return x;
      }
      if (iz == 0) {  // the tail beyond r (Marsaglia 1964)
        double xt = 0.0;
        double yt = 0.0;
        do {
          xt = -std::log(1.0 - uniform()) / kR;
          yt = -std::log(1.0 - uniform());
        } while (yt + yt < xt * xt);
        return hz > 0 ? kR + xt : -kR - xt;
      }
      // A wedge: accept under the density.
      if (z.f[iz] + uniform() * (z.f[iz - 1] - z.f[iz]) < std::exp(-0.5 * x * x)) return x;
    }
  }

 private:
  static constexpr double kR = 3.442619855899;       // start of the tail
  static constexpr double kV = 9.91256303526217e-3;  // area of each layer

  struct ZigguratTables {
    std::uint32_t k[128];
    double w[128];
    double f[128];
  };

  // Built once (thread-safe local static, no allocation), as in Marsaglia and Tsang's zigset.
  static const ZigguratTables& tables() noexcept {
    static const ZigguratTables z = [] {
      ZigguratTables t{};
      const double m1 = 2147483648.0;  // 2^31
      double dn = kR;
      double tn = dn;
      const double q = kV / std::exp(-0.5 * dn * dn);
      t.k[0] = static_cast<std::uint32_t>((dn / q) * m1);
      t.k[1] = 0;
      t.w[0] = q / m1;
      t.w[127] = dn / m1;
      t.f[0] = 1.0;
      t.f[127] = std::exp(-0.5 * dn * dn);
      for (int i = 126; i >= 1; --i) {
        dn = std::sqrt(-2.0 * std::log(kV / dn + std::exp(-0.5 * dn * dn)));
        t.k[i + 1] = static_cast<std::uint32_t>((dn / tn) * m1);
        tn = dn;
        t.f[i] = std::exp(-0.5 * dn * dn);
        t.w[i] = dn / m1;
      }
      return t;
    }();
    return z;
  }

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
};

}  // namespace ssl::tracking
