// MjpegDecoder on the TurboJPEG API (libjpeg-turbo 2.1).
#include "drivers/mjpeg_decoder.hpp"

#include <turbojpeg.h>

namespace ssl::drivers {

void MjpegDecoder::HandleDelete::operator()(void* handle) const { tjDestroy(handle); }

Result<MjpegDecoder> MjpegDecoder::create() {
  tjhandle h = tjInitDecompress();
  if (h == nullptr) return Error{std::string("libjpeg-turbo: ") + tjGetErrorStr2(nullptr)};
  return MjpegDecoder(h);
}

JpegResult MjpegDecoder::decodeLuma(const std::uint8_t* jpeg, std::size_t size,
                                    ImageView<std::uint8_t> out) {
  if (jpeg == nullptr || size < 4 || size > 0xFFFFFFFFu) return JpegResult::kCorrupt;
  int w = 0;
  int h = 0;
  int subsamp = 0;
  int colorspace = 0;
  if (tjDecompressHeader3(handle_.get(), jpeg, static_cast<unsigned long>(size), &w, &h, &subsamp,
                          &colorspace) != 0) {
    return JpegResult::kCorrupt;
  }
  if (w != out.width || h != out.height) return JpegResult::kWrongSize;
  // STOPONWARNING: a truncated or damaged frame is an error, not a partly grey image.
  if (tjDecompress2(handle_.get(), jpeg, static_cast<unsigned long>(size), out.data, w,
                    static_cast<int>(out.stride), h, TJPF_GRAY, TJFLAG_STOPONWARNING) != 0) {
    return JpegResult::kCorrupt;
  }
  return JpegResult::kOk;
}

const char* MjpegDecoder::lastError() const { return tjGetErrorStr2(handle_.get()); }

}  // namespace ssl::drivers
