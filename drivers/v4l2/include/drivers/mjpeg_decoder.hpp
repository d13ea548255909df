// MjpegDecoder: one MJPEG frame to an 8-bit luma image with libjpeg-turbo.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "base/image_view.hpp"
#include "base/result.hpp"

namespace ssl::drivers {

enum class JpegResult : std::uint8_t {
  kOk,
  kCorrupt,    // not a JPEG, truncated, or libjpeg-turbo warned (a partly decoded frame is
               // not used: a grey band in it could look like a landmark edge)
  kWrongSize,  // a valid JPEG of another width or height than `out`
};

// Decodes to grey directly (TJPF_GRAY): libjpeg skips the chroma IDCT and colour conversion,
// which is most of the work for 4:2:2 webcam MJPEG. Frames without Huffman tables (many USB
// cameras omit DHT, as the MJPEG AVI format allows) decode with the standard tables, which
// libjpeg-turbo supplies. One decoder per camera; not thread-safe; no allocation per frame.
class MjpegDecoder {
 public:
  static Result<MjpegDecoder> create();

  JpegResult decodeLuma(const std::uint8_t* jpeg, std::size_t size, ImageView<std::uint8_t> out);
  // libjpeg-turbo's message for the last kCorrupt.
  [[nodiscard]] const char* lastError() const;

 private:
  struct HandleDelete {
    void operator()(void* handle) const;
  };
  explicit MjpegDecoder(void* handle) : handle_(handle) {}
  std::unique_ptr<void, HandleDelete> handle_;
};

}  // namespace ssl::drivers
