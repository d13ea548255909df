// scheduleFrame / roisAroundHints: full frames on the beat and without a confident track;
// ROIs sized by the hints and clipped to the frame.
#include "tracking/roi_schedule.hpp"

#include <gtest/gtest.h>

namespace ssl::tracking {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

RoiHint hint(double x, double y, double radius_px = 10.0, double sigma_px = 2.0) {
  RoiHint h;
  h.in_image = true;
  h.centre_px = Eigen::Vector2d(x, y);
  h.radius_px = radius_px;
  h.sigma_px = sigma_px;
  return h;
}

TrackEstimate tracked(double confidence = 0.9) {
  TrackEstimate e;
  e.status = TrackStatus::kTracking;
  e.confidence = confidence;
  e.roi[0] = hint(320, 240, 20.0, 3.0);
  e.roi[1] = hint(200, 100);
  e.roi[2] = hint(450, 380);
  return e;
}

TEST(RoiSchedule, SquareOfTheMinimumSideAroundTheRoundedCentre) {
  const RoiScheduleConfig c;  // 100 px, 3 x radius + 4 sigma
  std::array<Rect, 3> rois{};
  std::array<RoiHint, 3> hints{hint(320.4, 239.6), RoiHint{}, RoiHint{}};
  ASSERT_EQ(roisAroundHints(hints, c, kWidth, kHeight, rois), 1);
  EXPECT_EQ(rois[0], (Rect{270, 190, 100, 100}));
}

TEST(RoiSchedule, LargePatternsGetLargerSquares) {
  const RoiScheduleConfig c;
  std::array<Rect, 3> rois{};
  // 3 x 40 + 4 x 5 = 140 px: half 70.
  std::array<RoiHint, 3> hints{hint(320, 240, 40.0, 5.0), RoiHint{}, RoiHint{}};
  ASSERT_EQ(roisAroundHints(hints, c, kWidth, kHeight, rois), 1);
  EXPECT_EQ(rois[0], (Rect{250, 170, 140, 140}));
  // The half side rounds up: 3 x 40 + 4 x 5.25 = 141 px, half 70.5 -> 71, a side of 142.
  hints[0] = hint(320, 240, 40.0, 5.25);
  ASSERT_EQ(roisAroundHints(hints, c, kWidth, kHeight, rois), 1);
  EXPECT_EQ(rois[0], (Rect{249, 169, 142, 142}));
}

TEST(RoiSchedule, ClippedAtTheFrameEdges) {
  const RoiScheduleConfig c;
  std::array<Rect, 3> rois{};
  std::array<RoiHint, 3> hints{hint(2, 3), hint(kWidth - 1, kHeight - 1), hint(-10, 240)};
  ASSERT_EQ(roisAroundHints(hints, c, kWidth, kHeight, rois), 3);
  EXPECT_EQ(rois[0], (Rect{0, 0, 52, 53}));
  EXPECT_EQ(rois[1], (Rect{kWidth - 51, kHeight - 51, 51, 51}));
  EXPECT_EQ(rois[2], (Rect{0, 190, 40, 100}));
}

TEST(RoiSchedule, SliversAndHintsOutOfTheImageAreLeftOut) {
  const RoiScheduleConfig c;
  std::array<Rect, 3> rois{};
  RoiHint out = hint(320, 240);
  out.in_image = false;
  // 7 px left of the right edge and 7 px below the top: less than 8 px wide / high.
  std::array<RoiHint, 3> hints{out, hint(kWidth + 43, 240), hint(320, -43)};
  EXPECT_EQ(roisAroundHints(hints, c, kWidth, kHeight, rois), 0);
  // 8 px is enough; the survivors are packed in hint order.
  hints = {hint(kWidth + 42, 240), out, hint(320, -42)};
  ASSERT_EQ(roisAroundHints(hints, c, kWidth, kHeight, rois), 2);
  EXPECT_EQ(rois[0], (Rect{kWidth - 8, 190, 8, 100}));
  EXPECT_EQ(rois[1], (Rect{270, 0, 100, 8}));
}

TEST(RoiSchedule, FullFrameOnTheBeat) {
  const RoiScheduleConfig c;  // every 10th
  const TrackEstimate e = tracked();
  for (std::uint64_t i = 0; i < 25; ++i) {
    const FrameSchedule s = scheduleFrame(i, e, c, kWidth, kHeight);
    EXPECT_EQ(s.full_frame, i % 10 == 0) << i;
    EXPECT_EQ(s.num_rois, s.full_frame ? 0 : 3) << i;
    EXPECT_EQ(s.activeRois().size(), static_cast<std::size_t>(s.num_rois));
  }
  RoiScheduleConfig every_frame;
  every_frame.full_frame_every = 1;
  EXPECT_TRUE(scheduleFrame(7, e, every_frame, kWidth, kHeight).full_frame);
}

TEST(RoiSchedule, FullFrameWithoutAConfidentTrack) {
  const RoiScheduleConfig c;
  TrackEstimate e = tracked(0.29);
  EXPECT_TRUE(scheduleFrame(1, e, c, kWidth, kHeight).full_frame);
  e.confidence = 0.3;
  EXPECT_FALSE(scheduleFrame(1, e, c, kWidth, kHeight).full_frame);
  for (const TrackStatus s :
       {TrackStatus::kNoTarget, TrackStatus::kTentative, TrackStatus::kLost}) {
    e.status = s;
    const FrameSchedule f = scheduleFrame(1, e, c, kWidth, kHeight);
    EXPECT_TRUE(f.full_frame);
    EXPECT_EQ(f.num_rois, 0);
  }
}

TEST(RoiSchedule, FullFrameWhenNoRoiSurvives) {
  const RoiScheduleConfig c;
  TrackEstimate e = tracked();
  for (RoiHint& h : e.roi) h.in_image = false;
  const FrameSchedule s = scheduleFrame(1, e, c, kWidth, kHeight);
  EXPECT_TRUE(s.full_frame);
  EXPECT_EQ(s.num_rois, 0);
  EXPECT_TRUE(s.activeRois().empty());
}

TEST(RoiSchedule, RoisFollowTheHints) {
  const RoiScheduleConfig c;
  const FrameSchedule s = scheduleFrame(3, tracked(), c, kWidth, kHeight);
  ASSERT_FALSE(s.full_frame);
  ASSERT_EQ(s.num_rois, 3);
  EXPECT_EQ(s.rois[0], (Rect{270, 190, 100, 100}));  // 3 x 20 + 4 x 3 = 72 px: the minimum
  EXPECT_EQ(s.rois[1], (Rect{150, 50, 100, 100}));
  EXPECT_EQ(s.rois[2], (Rect{400, 330, 100, 100}));
}

}  // namespace
}  // namespace ssl::tracking
