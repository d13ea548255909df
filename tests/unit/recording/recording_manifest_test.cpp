// The recording manifest: header and frame lines round trip; bad lines named and skipped.
#include "recording/recording_manifest.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace ssl::recording {
namespace {

Result<Manifest> parse(const std::string& text) {
  std::istringstream in(text);
  return parseManifest(in, "rec/manifest.txt");
}

TEST(RecordingManifest, RoundTrip) {
  RecordingHeader h;
  h.width = 640;
  h.height = 480;
  h.frame_rate_hz = 20.0;
  h.format = FrameFormat::kRaw;
  h.start_ns = 123;
  h.tick_ns = 2'000'000;
  h.config_hash = 0xfedcba9876543210ull;
  h.config_path = "/etc/auv homing/auv-homing.yaml";  // a space: the rest of the line
  h.sim_world_path = "/w.yaml";
  std::string text = formatHeader(h);
  ManifestFrame f;
  f.index = 0;
  f.sequence = 7;
  f.t_capture_ns = 50'000'000;
  f.file = "frames/00000000.pgm";
  text += formatFrameLine(f) + "\n";
  f.index = 1;
  f.sequence = 9;
  f.t_capture_ns = 150'000'000;
  f.file = "frames/00000001.pgm";
  text += formatFrameLine(f) + "\n";
  RecordingEnd e;
  e.end_ns = 4'000'000'000;
  e.frames = 2;
  e.skipped = 1;
  e.can = 99;
  text += formatEndLine(e) + "\n";
  const auto m = parse(text);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_TRUE(m->errors.empty());
  EXPECT_EQ(m->header.width, 640);
  EXPECT_EQ(m->header.height, 480);
  EXPECT_EQ(m->header.frame_rate_hz, 20.0);
  EXPECT_EQ(m->header.format, FrameFormat::kRaw);
  EXPECT_EQ(m->header.start_ns, 123);
  EXPECT_EQ(m->header.tick_ns, 2'000'000);
  EXPECT_EQ(m->header.config_hash, 0xfedcba9876543210ull);
  EXPECT_EQ(m->header.config_path, "/etc/auv homing/auv-homing.yaml");
  EXPECT_EQ(m->header.sim_world_path, "/w.yaml");
  ASSERT_EQ(m->frames.size(), 2U);
  EXPECT_EQ(m->frames[1].sequence, 9U);
  EXPECT_EQ(m->frames[1].t_capture_ns, 150'000'000);
  EXPECT_EQ(m->frames[1].file, "frames/00000001.pgm");
  EXPECT_EQ(m->frames[1].line, 10);
  ASSERT_TRUE(m->end);
  EXPECT_EQ(m->end->end_ns, 4'000'000'000);
  EXPECT_EQ(m->end->can, 99U);
}

TEST(RecordingManifest, BadFrameLinesAreSkippedAndNamed) {
  const auto m = parse(
      "ssl-homing-recording 1\n"
      "camera 320 240 15\n"
      "frames png\n"
      "start_ns 0\n"
      "frame 0 0 100 frames/a.png\n"
      "frame 1 1 notatime frames/b.png\n"  // line 6
      "frame 2 2 300 ../../etc/passwd\n"   // line 7
      "frame 3 3 50 frames/d.png\n"        // line 8: time goes backwards
      "frmae 4 4 400 frames/e.png\n"       // line 9
      "frame 5 5 500 frames/f.png\n"
      "end 600 frames 6\n");  // line 11
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->frames.size(), 2U);
  EXPECT_EQ(m->frames[1].index, 5U);
  ASSERT_EQ(m->errors.size(), 5U);
  EXPECT_EQ(m->errors[0].rfind("rec/manifest.txt:6: frame:", 0), 0U) << m->errors[0];
  EXPECT_EQ(m->errors[1].rfind("rec/manifest.txt:7: frame: file", 0), 0U) << m->errors[1];
  EXPECT_EQ(m->errors[2].rfind("rec/manifest.txt:8: frame 3:", 0), 0U) << m->errors[2];
  EXPECT_EQ(m->errors[3].rfind("rec/manifest.txt:9: unknown record", 0), 0U) << m->errors[3];
  EXPECT_EQ(m->errors[4].rfind("rec/manifest.txt:11: end:", 0), 0U) << m->errors[4];
  EXPECT_FALSE(m->end);
}

TEST(RecordingManifest, BadHeadersAreRefused) {
  auto m = parse("P5\n640 480\n");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message.rfind("rec/manifest.txt:1: not an ssl-homing recording", 0), 0U);
  m = parse("ssl-homing-recording 2\n");
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("version 2"), std::string::npos);
  m = parse("ssl-homing-recording 1\ncamera 640 480 20\nframes jpeg\n");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message.rfind("rec/manifest.txt:3: frames:", 0), 0U);
  m = parse("ssl-homing-recording 1\ncamera 640 480 20\nframes png\n");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "rec/manifest.txt: no start_ns line");
  m = parse("ssl-homing-recording 1\nframe 0 0 0 frames/a.png\n");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message.rfind("rec/manifest.txt:2: frame line before", 0), 0U);
}

TEST(RecordingManifest, FrameFormats) {
  EXPECT_TRUE(parseFrameFormat("png") == FrameFormat::kPng);
  EXPECT_TRUE(parseFrameFormat("raw") == FrameFormat::kRaw);
  EXPECT_FALSE(parseFrameFormat("PNG"));
  EXPECT_STREQ(frameFormatExtension(FrameFormat::kRaw), ".pgm");
  // FNV-1a test vectors.
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
}

}  // namespace
}  // namespace ssl::recording
