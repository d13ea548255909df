// checkBuffer: the order of the checks is the order of trust (the driver's flag first).
#include "drivers/buffer_check.hpp"

#include <linux/videodev2.h>

namespace ssl::drivers {

BufferVerdict checkBuffer(const DequeuedBuffer& b, std::uint32_t sizeimage, bool compressed) {
  if ((b.flags & V4L2_BUF_FLAG_ERROR) != 0) return BufferVerdict::kErrorFlag;
  if (b.bytesused > b.length) return BufferVerdict::kWrongSize;
  if (compressed) return b.bytesused == 0 ? BufferVerdict::kShort : BufferVerdict::kGood;
  if (b.bytesused < sizeimage) return BufferVerdict::kShort;
  return BufferVerdict::kGood;
}

const char* toString(BufferVerdict v) {
  switch (v) {
    case BufferVerdict::kGood:
      return "good";
    case BufferVerdict::kErrorFlag:
      return "V4L2_BUF_FLAG_ERROR";
    case BufferVerdict::kShort:
      return "short buffer";
    case BufferVerdict::kWrongSize:
      return "wrong size";
  }
  return "?";
}

}  // namespace ssl::drivers
