// checkBuffer: whether a dequeued V4L2 buffer holds a whole frame of the negotiated format.
#pragma once

#include <cstdint>

namespace ssl::drivers {

enum class BufferVerdict : std::uint8_t {
  kGood,
  kErrorFlag,  // V4L2_BUF_FLAG_ERROR: the driver says the data may be corrupt
  kShort,      // fewer bytes than the format needs (a raw frame cut short, an empty JPEG)
  kWrongSize,  // more bytes than the buffer holds, or (JPEG) a frame of another size
};

// What the checks need of one dequeued buffer.
struct DequeuedBuffer {
  std::uint32_t flags = 0;      // v4l2_buffer.flags
  std::uint32_t bytesused = 0;  // v4l2_buffer.bytesused
  std::uint32_t length = 0;     // v4l2_buffer.length: the mapped size
};

// Raw formats: the frame needs `sizeimage` bytes (VIDIOC_S_FMT's answer). Compressed
// formats (`compressed`): any non-zero size up to the buffer; the decoder checks the rest.
[[nodiscard]] BufferVerdict checkBuffer(const DequeuedBuffer& b, std::uint32_t sizeimage,
                                        bool compressed);

[[nodiscard]] const char* toString(BufferVerdict v);

}  // namespace ssl::drivers
