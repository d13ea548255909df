// ParticleFilter::resampleSystematic: one uniform draw, N evenly spaced pointers.
#include <algorithm>
#include <utility>

#include "tracking/particle_filter.hpp"

namespace ssl::tracking {

void ParticleFilter::resampleSystematic() noexcept {
  const std::size_t n = particles_.size();
  const double step = 1.0 / static_cast<double>(n);
  double pointer = rng_.uniform() * step;
  double cumulative = weights_[0];
  std::size_t src = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (pointer > cumulative && src + 1 < n) cumulative += weights_[++src];
    scratch_particles_[k] = particles_[src];
    pointer += step;
  }
  std::swap(particles_, scratch_particles_);  // swaps the buffers, allocates nothing
  std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
  std::fill(weights_.begin(), weights_.end(), step);
  ++counters_.resamples;
}

}  // namespace ssl::tracking
