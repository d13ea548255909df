// xoshiro256** and SplitMix64 (public-domain reference algorithms), Gaussian draws.
#include "sim/random.hpp"

#include <cmath>

namespace ssl::sim {
namespace {

std::uint64_t splitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

std::uint64_t rotl(std::uint64_t x, int k) {
  return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
}

}  // namespace

std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t state = seed;
  const std::uint64_t a = splitMix64(state);
  state = a ^ (stream * 0xD1B54A32D192ED03ULL);
  return splitMix64(state);
}

Rng::Rng(std::uint64_t seed) {
  std::uint64_t state = seed;
  for (std::uint64_t& s : s_) s = splitMix64(state);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5U, 7) * 9U;
  const std::uint64_t t = s_[1] << 17U;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }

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
