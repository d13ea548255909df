// Fuzz target: the PGM and PNG readers (ssl::io::decodeImage, what readImage calls).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "io/image_io.hpp"

// Properties: no crash, leak or undefined behaviour on any bytes; an error names the file;
// a decoded image is within the pixel limit and every pixel is readable.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string name = "fuzz.img";
  auto img = ssl::io::decodeImage(data, size, name);
  if (!img.ok()) {
    FUZZ_CHECK(img.error().message.rfind(name + ": ", 0) == 0);
    return 0;
  }
  FUZZ_CHECK(img->width() > 0 && img->height() > 0);
  FUZZ_CHECK(std::int64_t{img->width()} * img->height() <= ssl::io::kMaxImagePixels);
  unsigned sum = 0;
  for (int y = 0; y < img->height(); ++y) {
    const std::uint8_t* row = img->view().row(y);
    for (int x = 0; x < img->width(); ++x) sum += row[x];
  }
  // Keeps the reads (ASan checks each one) from being optimised away.
  volatile unsigned sink = sum;
  (void)sink;
  return 0;
}
