// The simulator's seed streams and Gaussian draws on base's xoshiro256** engine.
#include "sim/random.hpp"

#include <cmath>

namespace ssl::sim {
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t state = seed;
  const std::uint64_t a = Xoshiro256::splitmix64(state);
  state = a ^ (stream * 0xD1B54A32D192ED03ULL);
  return Xoshiro256::splitmix64(state);
}

Rng::Rng(std::uint64_t seed) : engine_(seed) {}

std::uint64_t Rng::next() { return engine_.next(); }

double Rng::uniform() { return engine_.uniform(); }

double Rng::gaussian() {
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

float Rng::gaussianFast() {
  const std::uint64_t r = next();
  const auto sum = static_cast<std::int32_t>((r & 0xFFFFU) + ((r >> 16U) & 0xFFFFU) +
                                             ((r >> 32U) & 0xFFFFU) + (r >> 48U));
  // Four uniforms on [0, 65535]: mean 2 * 65535, variance 4 * (65536^2 - 1) / 12.
  constexpr float kMean = 2.0F * 65535.0F;
  constexpr float kInvSigma = 1.0F / 37837.23F;  // 1 / sqrt(4 * (65536^2 - 1) / 12)
  return (static_cast<float>(sum) - kMean) * kInvSigma;
}

}  // namespace ssl::sim
