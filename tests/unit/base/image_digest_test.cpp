// imageDigest: equal images digest equal, whatever their stride; one changed pixel on a
// sampled row, a different size or a one-grey-level noise frame digest differently.
#include "base/image_digest.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "base/image.hpp"

namespace ssl {
namespace {

Image<std::uint8_t> noise(int w, int h, std::uint32_t seed) {
  Image<std::uint8_t> img(w, h);
  std::mt19937 rng(seed);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) img.view().row(y)[x] = static_cast<std::uint8_t>(rng() & 0xFF);
  }
  return img;
}

TEST(ImageDigest, SamePixelsSameDigestWhateverTheStride) {
  const Image<std::uint8_t> a = noise(643, 97, 1);  // width not a multiple of 8: the tail
  const Image<std::uint8_t> b = a;                  // a copy, its own (aligned) stride
  // The same pixels as a view into a wider buffer.
  Image<std::uint8_t> wide(700, 97, 0);
  for (int y = 0; y < 97; ++y) {
    for (int x = 0; x < 643; ++x) wide.view().row(y)[x] = a.view().row(y)[x];
  }
  const ImageView<const std::uint8_t> sub = wide.view().sub(0, 0, 643, 97);
  EXPECT_EQ(imageDigest(a.view()), imageDigest(b.view()));
  EXPECT_EQ(imageDigest(a.view()), imageDigest(sub));
  // Padding outside the view does not count.
  wide.view().row(5)[690] = 77;
  EXPECT_EQ(imageDigest(a.view()), imageDigest(wide.view().sub(0, 0, 643, 97)));
}

TEST(ImageDigest, AnyChangeOnASampledRowChangesIt) {
  Image<std::uint8_t> a = noise(640, 480, 2);
  const std::uint64_t d = imageDigest(a.view());
  for (const auto& [x, y] : {std::pair{0, 0}, {639, 0}, {637, 8}, {320, 476}, {7, 240}}) {
    Image<std::uint8_t> b = a;
    b.view().row(y)[x] ^= 1;  // one grey level, one pixel
    EXPECT_NE(imageDigest(b.view()), d) << x << "," << y;
  }
  // Rows between the sampled ones are not read (row_step 4); with row_step 1 they are.
  Image<std::uint8_t> c = a;
  c.view().row(1)[10] ^= 1;
  EXPECT_EQ(imageDigest(c.view()), d);
  EXPECT_NE(imageDigest(c.view(), 1), imageDigest(a.view(), 1));
}

TEST(ImageDigest, SizeAndNoiseChangeIt) {
  const Image<std::uint8_t> flat(640, 480, 100);
  const Image<std::uint8_t> flat_small(632, 480, 100);
  const Image<std::uint8_t> flat_short(640, 476, 100);
  EXPECT_NE(imageDigest(flat.view()), imageDigest(flat_small.view()));
  EXPECT_NE(imageDigest(flat.view()), imageDigest(flat_short.view()));
  // Two frames of the same scene with independent noise.
  EXPECT_NE(imageDigest(noise(640, 480, 3).view()), imageDigest(noise(640, 480, 4).view()));
}

}  // namespace
}  // namespace ssl
