// Tests of PGM/PNG reading and writing, including every malformed input we refuse.
#include "io/image_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ssl::io {
namespace {

// A path unique to the running test (ctest may run tests in parallel).
std::string tempPath(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::path(::testing::TempDir()) /
          (std::string("ssl_image_io_") + info->test_suite_name() + "_" + info->name() + suffix))
      .string();
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string bytes(static_cast<std::size_t>(std::max<std::streamoff>(in.tellg(), 0)), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

Image<std::uint8_t> testImage(int w, int h) {
  Image<std::uint8_t> img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      img.at(x, y) = static_cast<std::uint8_t>((x * 7 + y * 13) ^ (x * y));
  }
  return img;
}

void expectSame(const Image<std::uint8_t>& a, const Image<std::uint8_t>& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) ASSERT_EQ(a.at(x, y), b.at(x, y)) << x << "," << y;
  }
}

Result<Image<std::uint8_t>> decode(const std::string& bytes, const std::string& name) {
  return decodeImage(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), name);
}

TEST(ImageIo, PgmRoundTrip) {
  const Image<std::uint8_t> img = testImage(37, 23);  // odd width: stride != width
  const std::string path = tempPath(".pgm");
  ASSERT_TRUE(writePgm(path, img.view()).ok());
  EXPECT_EQ(readBytes(path).substr(0, 14), "P5\n37 23\n255\n" + std::string(1, '\0'));
  const auto back = readImage(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  expectSame(img, *back);
}

TEST(ImageIo, PngRoundTripGrey) {
  const Image<std::uint8_t> img = testImage(41, 19);
  const std::string path = tempPath(".png");
  ASSERT_TRUE(writePng(path, img.view()).ok());
  const auto back = readImage(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  expectSame(img, *back);
}

// The recorder's fast PNG: lossless too, from a strided view; a path it cannot create is an
// error naming it.
TEST(ImageIo, FastPngRoundTripGrey) {
  const Image<std::uint8_t> img = testImage(41, 19);  // stride (64-byte rows) != width
  const std::string path = tempPath(".png");
  ASSERT_TRUE(writePngFast(path, img.view()).ok());
  const auto back = readImage(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  expectSame(img, *back);
  const Status bad = writePngFast("/nonexistent-dir/x.png", img.view());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message.rfind("/nonexistent-dir/x.png: cannot create", 0), 0U)
      << bad.error().message;
  EXPECT_FALSE(writePngFast(path, ImageView<const std::uint8_t>{}).ok());
}

TEST(ImageIo, PngRgbIsReadAsBt601Luma) {
  const int w = 5;
  const int h = 3;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 17 % 256);
  const std::string path = tempPath(".png");
  ASSERT_TRUE(writePngRgb(path, rgb.data(), w, h).ok());
  const auto back = readImage(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->width(), w);
  ASSERT_EQ(back->height(), h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = &rgb[static_cast<std::size_t>((y * w + x) * 3)];
      EXPECT_NEAR(back->at(x, y), 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2], 1.0) << x << y;
    }
  }
}

TEST(ImageIo, PgmMaxvalBelow255IsRescaled) {
  const std::string bytes = std::string("P5\n4 1\n100\n") + '\0' + '\x32' + '\x63' + '\x64';
  const auto img = decode(bytes, "m.pgm");
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->at(0, 0), 0);
  EXPECT_EQ(img->at(1, 0), 128);  // 50 / 100 * 255 = 127.5, rounded up
  EXPECT_EQ(img->at(2, 0), 252);  // 99 / 100 * 255 = 252.45
  EXPECT_EQ(img->at(3, 0), 255);
}

TEST(ImageIo, PgmHeaderCommentsAndWhitespace) {
  // Pixel data starting with bytes that look like whitespace and '#': exactly one byte after
  // maxval belongs to the header.
  const std::string bytes =
      std::string("P5 # a comment\n# another\n3\t# width\n  2\r\n255\n") + "\n #abc";
  const auto img = decode(bytes, "c.pgm");
  ASSERT_TRUE(img.ok()) << img.error().message;
  ASSERT_EQ(img->width(), 3);
  ASSERT_EQ(img->height(), 2);
  EXPECT_EQ(img->at(0, 0), '\n');
  EXPECT_EQ(img->at(1, 0), ' ');
  EXPECT_EQ(img->at(2, 0), '#');
  EXPECT_EQ(img->at(2, 1), 'c');
}

// CRC-32 (ISO-HDLC, as PNG uses) so the tests can build valid chunks.
std::uint32_t crc32(const std::string& data) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (const char ch : data) {
    c ^= static_cast<std::uint8_t>(ch);
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFU;
}

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

std::string chunk(const std::string& type, const std::string& data) {
  return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc32(type + data));
}

const std::string kPngSig = "\x89PNG\r\n\x1a\n";

// A zlib stream holding `data` in one stored (uncompressed) deflate block, for IDAT.
std::string zlibStored(const std::string& data) {
  std::uint32_t a = 1;
  std::uint32_t b = 0;
  for (const char ch : data) {
    a = (a + static_cast<std::uint8_t>(ch)) % 65521U;
    b = (b + a) % 65521U;
  }
  const auto len = static_cast<std::uint16_t>(data.size());
  const auto nlen = static_cast<std::uint16_t>(~len);
  return std::string("\x78\x01\x01", 3) + static_cast<char>(len & 0xff) +
         static_cast<char>(len >> 8) + static_cast<char>(nlen & 0xff) +
         static_cast<char>(nlen >> 8) + data + be32((b << 16) | a);
}

// A one-row PNG: IHDR(width, 1, depth, colour type), optional extra chunks, one IDAT.
std::string onePng(std::uint32_t width, int depth, int colour_type, const std::string& row,
                   const std::string& extra = "") {
  const std::string ihdr = be32(width) + be32(1) + static_cast<char>(depth) +
                           static_cast<char>(colour_type) + std::string(3, '\0');
  return kPngSig + chunk("IHDR", ihdr) + extra + chunk("IDAT", zlibStored('\0' + row)) +
         chunk("IEND", "");
}

TEST(ImageIo, PngVariantsAreReducedToEightBitGrey) {
  // 16-bit grey: plain scaling (not libpng's linear -> sRGB curve).
  auto img = decode(onePng(3, 16, 0, std::string("\x00\x00\x80\x80\xff\xff", 6)), "g16.png");
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->at(0, 0), 0);
  EXPECT_EQ(img->at(1, 0), 128);
  EXPECT_EQ(img->at(2, 0), 255);
  // 16-bit RGB: red and mid grey.
  img =
      decode(onePng(2, 16, 2, std::string("\xff\xff\x00\x00\x00\x00\x80\x80\x80\x80\x80\x80", 12)),
             "rgb16.png");
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->at(0, 0), 76);  // 0.299 * 255
  EXPECT_EQ(img->at(1, 0), 128);
  // Palette: black, white, green.
  img = decode(onePng(3, 8, 3, std::string("\x00\x01\x02", 3),
                      chunk("PLTE", std::string("\x00\x00\x00\xff\xff\xff\x00\xff\x00", 9))),
               "pal.png");
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->at(0, 0), 0);
  EXPECT_EQ(img->at(1, 0), 255);
  EXPECT_EQ(img->at(2, 0), 150);  // 0.587 * 255
  // Grey + alpha: transparent pixels are composited onto white paper.
  img = decode(onePng(2, 8, 4, std::string("\x64\xff\x64\x00", 4)), "ga.png");
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->at(0, 0), 100);
  EXPECT_EQ(img->at(1, 0), 255);
}

struct BadInput {
  const char* label;
  std::string bytes;
  const char* expected;  // a substring of the message
};

std::vector<BadInput> badInputs() {
  const std::string ihdr_huge =
      be32(100000) + be32(100000) + std::string("\x08\x00\x00\x00\x00", 5);
  return {
      {"truncated", "P5\n4 4\n255\n" + std::string(10, 'x'), "truncated pixel data"},
      {"maxval0", "P5\n1 1\n0\nx", "maxval 0"},
      {"maxval65535", "P5\n1 1\n65535\nxx", "16-bit"},
      {"maxval300", "P5\n1 1\n300\nxx", "maxval 300"},
      {"zero_width", "P5\n0 5\n255\n", "zero image size"},
      {"zero_height", "P5\n5 0\n255\n", "zero image size"},
      {"huge_sides", "P5\n4000000000 4000000000\n255\nxx", "declares 4000000000x4000000000"},
      {"huge_tiny_file", "P5\n100000 100000\n255\nxx", "declares 100000x100000"},
      {"huge_digits", "P5\n99999999999999999999999999 1\n255\nx", "width too large"},
      {"non_numeric", "P5\nabc 3\n255\nxxx", "bad width"},
      {"negative", "P5\n-3 3\n255\nxxx", "bad width"},
      {"glued_token", "P5\n3x 3\n255\nxxx", "bad width"},
      {"header_ends", "P5\n3", "header ends"},
      {"no_pixels", "P5\n3 3\n255", "header ends"},
      {"text", "hello world\n", "not a PGM (P5) or PNG file"},
      {"p2_ascii_pgm", "P2\n1 1\n255\n0\n", "not a PGM (P5) or PNG file"},
      {"one_byte", "P", "not a PGM (P5) or PNG file"},
      {"empty", "", "empty"},
      {"corrupt_png", kPngSig + "this is not a PNG chunk stream at all", "PNG"},
      {"png_sig_only", kPngSig, "PNG"},
      {"png_bad_crc", kPngSig + be32(13) + "IHDR" + ihdr_huge + be32(0), "PNG"},
      {"png_huge",
       kPngSig + chunk("IHDR", ihdr_huge) + chunk("IDAT", "garbage") + chunk("IEND", ""),
       "declares 100000x100000"},
  };
}

TEST(ImageIo, BadInputsAreRefusedWithTheFileName) {
  for (const BadInput& bad : badInputs()) {
    const std::string name = std::string("bad-") + bad.label + ".img";
    const auto img = decode(bad.bytes, name);
    ASSERT_FALSE(img.ok()) << bad.label;
    const std::string& msg = img.error().message;
    EXPECT_EQ(msg.rfind(name + ": ", 0), 0U) << bad.label << ": " << msg;
    EXPECT_NE(msg.find(bad.expected), std::string::npos) << bad.label << ": " << msg;
  }
}

TEST(ImageIo, HugeDeclaredSizeReportsTheFileSize) {
  const std::string bytes = "P5\n100000 100000\n255\nxx";
  const auto img = decode(bytes, "h.pgm");
  ASSERT_FALSE(img.ok());
  EXPECT_NE(img.error().message.find("file has " + std::to_string(bytes.size()) + " bytes"),
            std::string::npos)
      << img.error().message;
}

TEST(ImageIo, TruncatedPngIsRefused) {
  const Image<std::uint8_t> img = testImage(64, 64);
  const std::string path = tempPath(".png");
  ASSERT_TRUE(writePng(path, img.view()).ok());
  const std::string full = readBytes(path);
  ASSERT_GT(full.size(), 100U);
  for (const std::size_t keep : {full.size() / 2, full.size() - 13, std::size_t{40}}) {
    const auto back = decode(full.substr(0, keep), "t.png");
    ASSERT_FALSE(back.ok()) << keep;
    EXPECT_EQ(back.error().message.rfind("t.png: ", 0), 0U) << back.error().message;
  }
}

TEST(ImageIo, ReadImageFromFiles) {
  const std::string empty = tempPath("_empty.pgm");
  writeBytes(empty, "");
  auto r = readImage(empty);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind(empty + ": ", 0), 0U) << r.error().message;

  const std::string text = tempPath(".txt");
  writeBytes(text, "just some text\n");
  r = readImage(text);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(text + ": not a PGM (P5) or PNG file"), std::string::npos)
      << r.error().message;

  const std::string missing = tempPath("_does_not_exist.pgm");
  r = readImage(missing);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind(missing + ": cannot open", 0), 0U) << r.error().message;

  const std::string truncated = tempPath("_truncated.pgm");
  writeBytes(truncated, "P5\n640 480\n255\n" + std::string(1000, 'x'));
  r = readImage(truncated);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("expected 307200 bytes, got 1000"), std::string::npos)
      << r.error().message;
}

TEST(ImageIo, WritingRefusesEmptyImagesAndBadPaths) {
  const Image<std::uint8_t> empty;
  EXPECT_FALSE(writePgm(tempPath(".pgm"), empty.view()).ok());
  EXPECT_FALSE(writePng(tempPath(".png"), empty.view()).ok());
  EXPECT_FALSE(writePngRgb(tempPath(".png"), nullptr, 3, 3).ok());
  const Image<std::uint8_t> img = testImage(4, 4);
  const std::string bad = "/nonexistent-dir-for-ssl-tests/x.pgm";
  const Status st = writePgm(bad, img.view());
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message.rfind(bad + ": ", 0), 0U);
  EXPECT_FALSE(writePng("/nonexistent-dir-for-ssl-tests/x.png", img.view()).ok());
}

}  // namespace
}  // namespace ssl::io
