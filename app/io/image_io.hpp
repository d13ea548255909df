// Reading and writing 8-bit grey images: PGM (P5) and PNG (grey, grey+alpha, RGB, RGBA, palette).
#pragma once

#include <cstdint>
#include <string>

#include "base/image.hpp"
#include "base/result.hpp"

namespace ssl::io {

// Largest image accepted (pixels); a header declaring more is refused before allocating.
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 26;  // 64 Mpx

// Reads PGM (P5, maxval 1..255) or PNG, chosen by content (magic bytes), not by extension.
// Colour PNGs are converted to luma (ITU-R BT.601 weights); 16-bit PNGs are reduced to 8 bits.
// Errors name the file and what is wrong: "img.pgm: truncated pixel data (expected 307200
// bytes, got 1000)", "x.txt: not a PGM (P5) or PNG file".
Result<Image<std::uint8_t>> readImage(const std::string& path);

// Decodes from memory (same rules; `name` is used in messages). What readImage calls.
Result<Image<std::uint8_t>> decodeImage(const std::uint8_t* bytes, std::size_t size,
                                        const std::string& name);

Status writePgm(const std::string& path, ImageView<const std::uint8_t> image);
Status writePng(const std::string& path, ImageView<const std::uint8_t> image);
// The same, tuned for speed (Up filter, run-length zlib): what recordings use. About 20x less
// CPU than writePng on noisy camera frames, for a file about as small.
Status writePngFast(const std::string& path, ImageView<const std::uint8_t> image);
// RGB (3 bytes per pixel, packed rows of 3 * width), for detection overlays.
Status writePngRgb(const std::string& path, const std::uint8_t* rgb, int width, int height);

}  // namespace ssl::io
