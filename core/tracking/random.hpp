// Rng: the tracker's random draws: base's xoshiro256** engine and Gaussian samples (ziggurat).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "base/xoshiro256.hpp"

namespace ssl::tracking {

// The engine is base's Xoshiro256 (why not <random>: see there). Bit-for-bit reproducibility
// then rests only on std::exp, std::log and std::sqrt (the ziggurat's tables and its rare
// slow path): sqrt is correctly rounded everywhere (IEEE 754), exp and log are not required
// to be, so two libms may differ in the last bit of a sample. On one platform (compiler,
// libm, flags) a seed always gives the same sequence. Allocates nothing; a value type the
// filter owns.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) noexcept : engine_(seed) {}

  void reseed(std::uint64_t seed) noexcept { engine_.reseed(seed); }

  // Next raw 64-bit output.
  std::uint64_t next() noexcept { return engine_.next(); }

  // Uniform in [0, 1): the top 53 bits, so every value is an exact multiple of 2^-53.
  double uniform() noexcept { return engine_.uniform(); }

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

  Xoshiro256 engine_;
};

}  // namespace ssl::tracking
