// The fast SSL matching kernels: the paper's M and the multi-scale normalised response.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "base/image_view.hpp"
#include "base/rect.hpp"
#include "base/result.hpp"
#include "detect/match_params.hpp"
#include "detect/padded_frame.hpp"

namespace ssl::detect {

// How the kernels run (see match_kernel.cpp for the full story): for each output row and
// each block of pixels, for each group of four directions, the window steps xi run in order
// with the block's sums held in vector registers; for a fixed xi the three taps are constant
// offsets from the block, so every load is contiguous (whole-row offsets for the vertical
// directions). Vectors are GCC/Clang vector extensions, so the same code compiles to
// AVX-512, AVX2 or SSE2 (x86-64, one build per ISA picked at run time) and to NEON
// (AArch64). Nothing is allocated.

// Writes the paper's M for every pixel of each ROI (clipped to the frame) into `out`, which
// has the frame's size. Pixels outside the ROIs are not touched. The frame must have been
// loaded (at least over each ROI grown by the window).
Status computeMatch(const PaddedFrame& frame, std::span<const Rect> rois, const MatchParams& params,
                    ImageView<float> out);

// Writes the multi-scale response (ResponseParams) of every pixel of each ROI: `score` the
// best score over the valid windows (0 if none is positive), `scale` the index of that
// window in params.windows (kNoScale if none).
Status computeResponse(const PaddedFrame& frame, std::span<const Rect> rois,
                       const ResponseParams& params, ImageView<float> score,
                       ImageView<std::uint8_t> scale);

// Checks parameters once (windows ascending, within kMaxWindow, p in (0, 1), ...).
Status validate(const MatchParams& params);
Status validate(const ResponseParams& params);

// Which instruction set the kernels dispatch to on this CPU ("avx512", "avx2", "sse2",
// "neon"), for reports.
const char* kernelIsa();
// Restricts dispatch to `isa` or narrower ("avx512", "avx2", anything else: the baseline),
// so tests and benchmarks can exercise every compiled path. Call before running kernels
// (not thread-safe against concurrent kernel calls). Returns the ISA now in use.
const char* limitKernelIsa(std::string_view isa);

}  // namespace ssl::detect
