// Naive per-pixel scalar versions of the SSL kernels: the reference the fast ones must equal.
#pragma once

#include <cstdint>

#include "base/image_view.hpp"
#include "detect/match_params.hpp"

namespace ssl::detect {

// The paper's M straight from the definition, one pixel at a time, bounds-checked.
void computeMatchReference(ImageView<const float> image, const MatchParams& params,
                           ImageView<float> out);

// The multi-scale normalised response straight from the definition (match_params.hpp).
void computeResponseReference(ImageView<const float> image, const ResponseParams& params,
                              ImageView<float> score, ImageView<std::uint8_t> scale);

}  // namespace ssl::detect
