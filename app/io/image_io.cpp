// PGM (P5) and PNG reading and writing; every input is checked before anything is allocated.
#include "io/image_io.hpp"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace ssl::io {
namespace {

// Largest file readImage loads: a PGM at the pixel limit plus room for a header. A PNG is
// never larger than that for an image it is allowed to hold.
constexpr std::int64_t kMaxFileBytes = kMaxImagePixels + (std::int64_t{1} << 20);

Error fail(const std::string& name, const std::string& message) {
  return Error{name + ": " + message};
}

bool isSpace(std::uint8_t c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Reads PGM header fields: whitespace- and comment-separated decimal integers.
class PgmHeaderReader {
 public:
  static constexpr std::int64_t kMaxField = std::int64_t{1} << 40;

  PgmHeaderReader(const std::uint8_t* bytes, std::size_t size) : bytes_(bytes), size_(size) {}

  // Parses the next decimal integer into *out; returns an error message (without the file
  // name) or an empty string.
  std::string next(const char* field, std::int64_t* out) {
    skipSpaceAndComments();
    if (pos_ >= size_) return std::string("header ends before ") + field;
    if (bytes_[pos_] < '0' || bytes_[pos_] > '9') {
      return std::string("bad ") + field + " in header (expected a decimal number, got '" +
             printable(bytes_[pos_]) + "')";
    }
    std::int64_t v = 0;
    while (pos_ < size_ && bytes_[pos_] >= '0' && bytes_[pos_] <= '9') {
      v = v * 10 + (bytes_[pos_] - '0');
      ++pos_;
      // Callers refuse anything past int32 anyway; stopping here keeps v from overflowing.
      if (v > kMaxField)
        return std::string(field) + " too large (more than " + std::to_string(kMaxField) + ")";
    }
    if (pos_ < size_ && !isSpace(bytes_[pos_])) {
      return std::string("bad ") + field +
             " in header (expected whitespace after the number, got '" + printable(bytes_[pos_]) +
             "')";
    }
    *out = v;
    return {};
  }

  [[nodiscard]] std::size_t pos() const { return pos_; }
  void advance() { ++pos_; }

 private:
  void skipSpaceAndComments() {
    while (pos_ < size_) {
      if (isSpace(bytes_[pos_])) {
        ++pos_;
      } else if (bytes_[pos_] == '#') {
        while (pos_ < size_ && bytes_[pos_] != '\n' && bytes_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }

  static std::string printable(std::uint8_t c) {
    if (c >= 0x20 && c < 0x7f) return std::string(1, static_cast<char>(c));
    std::ostringstream s;
    s << "\\x" << std::hex << static_cast<int>(c);
    return s.str();
  }

  const std::uint8_t* bytes_;
  std::size_t size_;
  std::size_t pos_ = 2;  // after "P5"
};

Result<Image<std::uint8_t>> decodePgm(const std::uint8_t* bytes, std::size_t size,
                                      const std::string& name) {
  PgmHeaderReader header(bytes, size);
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::int64_t maxval = 0;
  for (const auto& [field, out] :
       {std::pair{"width", &width}, std::pair{"height", &height}, std::pair{"maxval", &maxval}}) {
    const std::string err = header.next(field, out);
    if (!err.empty()) return fail(name, err);
  }
  constexpr std::int64_t kMaxSide = std::numeric_limits<int>::max();
  if (width <= 0 || height <= 0) {
    return fail(name,
                "zero image size (" + std::to_string(width) + "x" + std::to_string(height) + ")");
  }
  if (width > kMaxSide || height > kMaxSide) {
    return fail(name, "declares " + std::to_string(width) + "x" + std::to_string(height) +
                          ", beyond the largest supported side of " + std::to_string(kMaxSide));
  }
  if (maxval == 0) return fail(name, "maxval 0 is invalid (must be 1..255)");
  if (maxval > 255) {
    return fail(name, "maxval " + std::to_string(maxval) +
                          " (16-bit PGM) is not supported: only 8-bit PGM (maxval 1..255)");
  }
  // Exactly one whitespace byte separates maxval from the pixels (which may start with a
  // byte that looks like whitespace).
  if (header.pos() >= size) return fail(name, "header ends before the pixel data");
  header.advance();
  const std::int64_t pixels = width * height;  // both <= 2^31 - 1: no overflow
  const auto available = static_cast<std::int64_t>(size - header.pos());
  const std::string dims = std::to_string(width) + "x" + std::to_string(height);
  if (pixels > kMaxImagePixels) {
    return fail(name, "declares " + dims + " (" + std::to_string(pixels) + " pixels, limit " +
                          std::to_string(kMaxImagePixels) + ") but file has " +
                          std::to_string(size) + " bytes");
  }
  if (pixels > available) {
    return fail(name, "truncated pixel data (declares " + dims + ", expected " +
                          std::to_string(pixels) + " bytes, got " + std::to_string(available) +
                          ")");
  }
  Image<std::uint8_t> img(static_cast<int>(width), static_cast<int>(height));
  const std::uint8_t* src = bytes + header.pos();
  for (int y = 0; y < img.height(); ++y) {
    std::uint8_t* row = img.view().row(y);
    for (int x = 0; x < img.width(); ++x, ++src) {
      const int v = *src;
      if (v > maxval) {
        return fail(name, "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") value " +
                              std::to_string(v) + " exceeds maxval " + std::to_string(maxval));
      }
      // Rescale to 0..255 with rounding so maxval maps to 255.
      row[x] = static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
    }
  }
  return img;
}

// RAII for png_image: png_image_free is safe to call after a failure too.
struct PngImage {
  png_image image{};
  PngImage() {
    image.version = PNG_IMAGE_VERSION;
    image.opaque = nullptr;
  }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
  ~PngImage() { png_image_free(&image); }
};

std::string pngMessage(const png_image& image) {
  // message is a NUL-terminated fixed buffer filled by libpng.
  const std::string m(image.message, strnlen(image.message, sizeof(image.message)));
  return m.empty() ? std::string("unknown libpng error") : m;
}

Result<Image<std::uint8_t>> decodePng(const std::uint8_t* bytes, std::size_t size,
                                      const std::string& name) {
  PngImage png;
  if (png_image_begin_read_from_memory(&png.image, bytes, size) == 0) {
    return fail(name, "bad PNG: " + pngMessage(png.image));
  }
  const std::int64_t width = png.image.width;
  const std::int64_t height = png.image.height;
  if (width <= 0 || height <= 0) return fail(name, "zero image size");
  if (width * height > kMaxImagePixels) {
    return fail(name, "declares " + std::to_string(width) + "x" + std::to_string(height) +
                          ", more than the limit of " + std::to_string(kMaxImagePixels) +
                          " pixels");
  }
  const bool colour = (png.image.format & PNG_FORMAT_FLAG_COLOR) != 0;
  const bool wide = (png.image.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  // Transparent pixels are composited onto white paper. Colour is decoded as RGB and reduced
  // to luma here with BT.601 weights (libpng's own RGB->grey works in linear light). 16-bit
  // files are decoded as 16-bit and shifted down here: libpng's 16 -> 8 bit reduction
  // assumes 16-bit data is linear and applies the sRGB curve (0x8080 would become 186).
  png_color white{255, 255, 255};
  Image<std::uint8_t> img(static_cast<int>(width), static_cast<int>(height));
  if (!colour && !wide) {
    png.image.format = PNG_FORMAT_GRAY;
    if (png_image_finish_read(&png.image, &white, img.data(), static_cast<png_int_32>(img.stride()),
                              nullptr) == 0) {
      return fail(name, "bad PNG: " + pngMessage(png.image));
    }
    return img;
  }
  const int channels = colour ? 3 : 1;
  const auto count = static_cast<std::size_t>(width * height * channels);
  std::vector<std::uint8_t> buf8;
  std::vector<std::uint16_t> buf16;
  int ok = 0;
  if (wide) {
    png.image.format = colour ? PNG_FORMAT_LINEAR_RGB : PNG_FORMAT_LINEAR_Y;
    buf16.resize(count);
    ok = png_image_finish_read(&png.image, &white, buf16.data(),
                               static_cast<png_int_32>(width * channels), nullptr);
  } else {
    png.image.format = PNG_FORMAT_RGB;
    buf8.resize(count);
    ok = png_image_finish_read(&png.image, &white, buf8.data(),
                               static_cast<png_int_32>(width * channels), nullptr);
  }
  if (ok == 0) return fail(name, "bad PNG: " + pngMessage(png.image));
  const auto component = [&](std::size_t i) -> int {
    return wide ? (buf16[i] * 255 + 32767) / 65535 : buf8[i];
  };
  std::size_t i = 0;
  for (int y = 0; y < img.height(); ++y) {
    std::uint8_t* row = img.view().row(y);
    for (int x = 0; x < img.width(); ++x, i += static_cast<std::size_t>(channels)) {
      // 0.299 R + 0.587 G + 0.114 B in 1/1000, rounded.
      row[x] = static_cast<std::uint8_t>(
          colour
              ? (299 * component(i) + 587 * component(i + 1) + 114 * component(i + 2) + 500) / 1000
              : component(i));
    }
  }
  return img;
}

std::string errnoText() { return std::strerror(errno); }

}  // namespace

Result<Image<std::uint8_t>> decodeImage(const std::uint8_t* bytes, std::size_t size,
                                        const std::string& name) {
  if (bytes == nullptr || size == 0) return fail(name, "empty file");
  static constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= sizeof(kPngSignature) && std::equal(kPngSignature, kPngSignature + 8, bytes)) {
    return decodePng(bytes, size, name);
  }
  if (size >= 2 && bytes[0] == 'P' && bytes[1] == '5') return decodePgm(bytes, size, name);
  return fail(name, "not a PGM (P5) or PNG file");
}

Result<Image<std::uint8_t>> readImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return fail(path, "cannot open (" + errnoText() + ")");
  const std::streamoff size = in.tellg();
  if (size < 0) return fail(path, "cannot determine the file size");
  if (size > kMaxFileBytes) {
    return fail(path, "file is " + std::to_string(size) + " bytes, more than the " +
                          std::to_string(kMaxFileBytes) + " accepted");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  // size <= kMaxFileBytes: it fits a 32-bit std::streamsize (armhf) as well.
  if (size > 0 &&
      !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    return fail(path, "read error");
  }
  return decodeImage(bytes.data(), bytes.size(), path);
}

Status writePgm(const std::string& path, ImageView<const std::uint8_t> image) {
  if (image.empty()) return fail(path, "refusing to write an empty image");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return fail(path, "cannot create (" + errnoText() + ")");
  out << "P5\n" << image.width << ' ' << image.height << "\n255\n";
  for (int y = 0; y < image.height; ++y) {
    out.write(reinterpret_cast<const char*>(image.row(y)), image.width);
  }
  out.close();
  if (!out) return fail(path, "write error");
  return {};
}

namespace {

Status writePngFormat(const std::string& path, const std::uint8_t* data, int width, int height,
                      std::ptrdiff_t row_stride, png_uint_32 format) {
  if (data == nullptr || width <= 0 || height <= 0) {
    return fail(path, "refusing to write an empty image");
  }
  PngImage png;
  png.image.width = static_cast<png_uint_32>(width);
  png.image.height = static_cast<png_uint_32>(height);
  png.image.format = format;
  if (png_image_write_to_file(&png.image, path.c_str(), 0, data,
                              static_cast<png_int_32>(row_stride), nullptr) == 0) {
    return fail(path, "cannot write PNG: " + pngMessage(png.image));
  }
  return {};
}

}  // namespace

Status writePng(const std::string& path, ImageView<const std::uint8_t> image) {
  return writePngFormat(path, image.data, image.width, image.height, image.stride, PNG_FORMAT_GRAY);
}

namespace {

// libpng's low-level API reports errors by longjmp: the handler keeps the message and jumps
// back to writeFastRows(), which holds no C++ object across its setjmp.
struct FastWriteError {
  char message[128];
};

[[noreturn]] void fastWriteError(png_structp png, png_const_charp message) {
  auto* e = static_cast<FastWriteError*>(png_get_error_ptr(png));
  std::snprintf(e->message, sizeof e->message, "%s", message);
  png_longjmp(png, 1);
}

void fastWriteWarning(png_structp /*png*/, png_const_charp /*message*/) {}

bool writeFastRows(FILE* file, const std::uint8_t* data, int width, int height,
                   std::ptrdiff_t stride, FastWriteError* error) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, error, fastWriteError, fastWriteWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // Up filter + run-length zlib: on the simulator's noisy 640x480 frames 2.9 ms of CPU
  // instead of the default's 56 ms (level 6, adaptive filters), for a file of 46 % of the raw
  // size instead of 45 % (tests/bench/record_bench.cpp).
  png_set_filter(png, 0, PNG_FILTER_UP);
  png_set_compression_strategy(png, Z_RLE);
  png_set_compression_level(png, 1);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, data + y * stride);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

Status writePngFast(const std::string& path, ImageView<const std::uint8_t> image) {
  if (image.empty()) return fail(path, "refusing to write an empty image");
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return fail(path, "cannot create (" + errnoText() + ")");
  FastWriteError error{};
  const bool ok = writeFastRows(file, image.data, image.width, image.height, image.stride, &error);
  const bool closed = std::fclose(file) == 0;
  if (!ok) {
    return fail(path, std::string("cannot write PNG: ") +
                          (error.message[0] != '\0' ? error.message : "libpng failed"));
  }
  if (!closed) return fail(path, "write error (" + errnoText() + ")");
  return {};
}

Status writePngRgb(const std::string& path, const std::uint8_t* rgb, int width, int height) {
  return writePngFormat(path, rgb, width, height, std::ptrdiff_t{3} * width, PNG_FORMAT_RGB);
}

}  // namespace ssl::io
