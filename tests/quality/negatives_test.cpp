// No detection where there is no target: real photographs and the look-alikes that excite
// the matching function (plain circle, equal-width bullseye, checkerboard, ...).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "detect/detector.hpp"
#include "io/image_io.hpp"

namespace ssl::detect {
namespace {

namespace fs = std::filesystem;

int countDetections(ImageView<const std::uint8_t> img, const std::string& what) {
  auto det = Detector::create(DetectorConfig{}, TargetGeometry::defaultA3(), img.width, img.height);
  EXPECT_TRUE(det) << det.error().message;
  if (!det) return -1;
  LandmarkList lm;
  EXPECT_TRUE(det->detect(img, {}, lm));
  for (const Landmark& l : lm) {
    std::printf(
        "[negatives]   %s: false detection at (%.1f, %.1f) score %.3f radius %.1f fit %.2f\n",
        what.c_str(), double{l.x}, double{l.y}, double{l.score}, double{l.radius_px},
        double{l.profile_fit});
  }
  return lm.count;
}

// Box-filter downscale by an integer factor (the GNOME backgrounds are 4096 px square).
Image<std::uint8_t> downscale(const Image<std::uint8_t>& in, int f) {
  Image<std::uint8_t> out(in.width() / f, in.height() / f);
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) {
      int sum = 0;
      for (int dy = 0; dy < f; ++dy)
        for (int dx = 0; dx < f; ++dx) sum += in.at(x * f + dx, y * f + dy);
      out.at(x, y) = static_cast<std::uint8_t>(sum / (f * f));
    }
  }
  return out;
}

Image<std::uint8_t> crop(const Image<std::uint8_t>& in, int x0, int y0, int w, int h) {
  Image<std::uint8_t> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = in.at(x0 + x, y0 + y);
  return out;
}

// Real photographs: scikit-image's sample images and Debian's GNOME backgrounds, installed
// by scripts/install-deps.sh. Missing data fails the test: it must not pass by skipping.
std::vector<fs::path> naturalImages() {
  std::vector<fs::path> out;
  const fs::path skimage = "/usr/lib/python3/dist-packages/skimage/data";
  const fs::path gnome = "/usr/share/backgrounds/gnome";
  if (fs::is_directory(skimage)) {
    for (const auto& e : fs::directory_iterator(skimage)) {
      if (e.path().extension() == ".png") out.push_back(e.path());
    }
  }
  // GNOME ships WebP: convert once into the build tree with dwebp (package webp).
  const fs::path converted = fs::path(SSL_BINARY_DIR) / "testdata" / "gnome-backgrounds";
  fs::create_directories(converted);
  if (fs::is_directory(gnome)) {
    for (const auto& e : fs::directory_iterator(gnome)) {
      if (e.path().extension() != ".webp") continue;
      const fs::path png = converted / (e.path().stem().string() + ".png");
      if (!fs::exists(png)) {
        const std::string cmd =
            "dwebp -quiet '" + e.path().string() + "' -o '" + png.string() + "'";
        EXPECT_EQ(std::system(cmd.c_str()), 0) << "dwebp failed: " << cmd;
      }
      if (fs::exists(png)) out.push_back(png);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Negatives, NoDetectionOnNaturalImages) {
  const std::vector<fs::path> images = naturalImages();
  // scikit-image has ~40 PNG samples, GNOME 43 ships 15 WebP backgrounds.
  ASSERT_GE(images.size(), 30U) << "sample photographs missing: run scripts/install-deps.sh "
                                   "(python3-skimage, gnome-backgrounds, webp)";
  int frames = 0;
  int detections = 0;
  for (const fs::path& p : images) {
    auto img = io::readImage(p.string());
    if (!img) {
      // A few skimage files are not 8-bit grey/RGB PNGs we read (none expected); say so.
      ADD_FAILURE() << img.error().message;
      continue;
    }
    if (img->width() > 2048) {
      // The 4096 px backgrounds: the whole picture at 1024 px, and a full-resolution crop.
      const Image<std::uint8_t> small = downscale(*img, 4);
      detections += countDetections(small.view(), p.filename().string() + " /4");
      const Image<std::uint8_t> c =
          crop(*img, img->width() / 2 - 320, img->height() / 2 - 240, 640, 480);
      detections += countDetections(c.view(), p.filename().string() + " crop");
      frames += 2;
    } else {
      detections += countDetections(img->view(), p.filename().string());
      ++frames;
    }
  }
  std::printf("[negatives] natural images: %d frames from %zu files, %d detections\n", frames,
              images.size(), detections);
  EXPECT_EQ(detections, 0);
}

// Synthetic look-alikes, each drawn at several sizes with mild noise.
using Painter = float (*)(double r_px, double dx, double dy, double size);

Image<std::uint8_t> paint(Painter f, double size, unsigned seed) {
  Image<std::uint8_t> img(640, 480);
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0F, 2.0F);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      // 4x4 supersampling, as the renderer does, so edges are anti-aliased.
      float acc = 0.0F;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double dx = x + (sx + 0.5) / 4.0 - 0.5 - 320.3;
          const double dy = y + (sy + 0.5) / 4.0 - 0.5 - 240.6;
          acc += f(std::hypot(dx, dy), dx, dy, size);
        }
      const float v = 25.0F + 205.0F * acc / 16.0F + noise(rng);
      img.at(x, y) = static_cast<std::uint8_t>(std::clamp(v, 0.0F, 255.0F));
    }
  }
  return img;
}

struct LookAlike {
  const char* name;
  Painter paint;
  friend void PrintTo(const LookAlike& l, std::ostream* os) { *os << l.name; }
};

class LookAlikes : public ::testing::TestWithParam<LookAlike> {};

TEST_P(LookAlikes, NoDetection) {
  int detections = 0;
  unsigned seed = 1;
  for (double size : {8.0, 15.0, 30.0, 60.0, 120.0}) {
    const Image<std::uint8_t> img = paint(GetParam().paint, size, seed++);
    detections += countDetections(img.view(), std::string(GetParam().name) + " size " +
                                                  std::to_string(static_cast<int>(size)));
  }
  EXPECT_EQ(detections, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Synthetic, LookAlikes,
    ::testing::Values(
        LookAlike{"uniform", [](double, double, double, double) { return 0.5F; }},
        LookAlike{"gradient",
                  [](double, double dx, double dy, double) {
                    return static_cast<float>(std::clamp(0.5 + (dx + 0.5 * dy) / 800.0, 0.0, 1.0));
                  }},
        LookAlike{"plain circle",
                  [](double r, double, double, double size) { return r < size ? 0.0F : 1.0F; }},
        LookAlike{"ring", [](double r, double, double,
                             double size) { return r < size && r > 0.6 * size ? 0.0F : 1.0F; }},
        // Bullseye of equal-width rings (the linear, not geometric, cousin of our pattern).
        LookAlike{"bullseye",
                  [](double r, double, double, double size) {
                    if (r >= size) return 1.0F;
                    return static_cast<int>(r / (size / 6.0)) % 2 == 0 ? 1.0F : 0.0F;
                  }},
        LookAlike{"checkerboard",
                  [](double, double dx, double dy, double size) {
                    const int cx = static_cast<int>(std::floor(dx / size));
                    const int cy = static_cast<int>(std::floor(dy / size));
                    return (cx + cy) % 2 == 0 ? 1.0F : 0.0F;
                  }},
        LookAlike{"random texture",
                  [](double, double dx, double dy, double size) {
                    // Value noise: a hash of the cell, so it is repeatable.
                    const auto cx = static_cast<unsigned>(std::floor(dx / (size / 4.0)) + 1000.0);
                    const auto cy = static_cast<unsigned>(std::floor(dy / (size / 4.0)) + 1000.0);
                    const unsigned h = (cx * 73856093U) ^ (cy * 19349663U);
                    return static_cast<float>((h >> 8) % 256) / 255.0F;
                  }}),
    [](const ::testing::TestParamInfo<LookAlike>& param_info) {
      std::string out;
      for (const char* c = param_info.param.name; *c != 0; ++c) {
        if (std::isalnum(static_cast<unsigned char>(*c)) != 0) out += *c;
      }
      return out;
    });

}  // namespace
}  // namespace ssl::detect
