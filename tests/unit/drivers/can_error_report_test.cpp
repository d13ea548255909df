// Tests of decodeCanErrorFrame on frames laid out as linux/can/error.h documents them.
#include "drivers/can_error_report.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

namespace ssl::drivers {
namespace {

hal::CanFrame errorFrame(std::uint32_t err_class, std::array<std::uint8_t, 8> data) {
  hal::CanFrame f;
  f.flags = hal::CanFrame::kFlagError;
  f.id = err_class;
  f.dlc = CAN_ERR_DLC;
  f.data = data;
  return f;
}

TEST(CanErrorReport, BusOffImpliesBusOff) {
  const auto r = decodeCanErrorFrame(errorFrame(CAN_ERR_BUSOFF, {}));
  EXPECT_TRUE(r.bus_off);
  EXPECT_EQ(r.impliedState(), hal::CanBusState::kBusOff);
  EXPECT_EQ(describe(r), "bus-off");
}

TEST(CanErrorReport, ControllerPassiveWithCounters) {
  const auto r = decodeCanErrorFrame(errorFrame(
      CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_WARNING, 0, 0, 0, 0, 135, 97}));
  EXPECT_TRUE(r.controller);
  EXPECT_TRUE(r.error_passive);
  EXPECT_TRUE(r.warning);
  EXPECT_FALSE(r.rx_overflow);
  ASSERT_TRUE(r.has_counters);
  EXPECT_EQ(r.tx_error_counter, 135);
  EXPECT_EQ(r.rx_error_counter, 97);
  EXPECT_EQ(r.impliedState(), hal::CanBusState::kErrorPassive);
  EXPECT_EQ(describe(r), "controller: warning error-passive (tx 135, rx 97)");
}

TEST(CanErrorReport, WarningAloneLeavesTheStateAlone) {
  const auto r = decodeCanErrorFrame(
      errorFrame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_WARNING, 0, 0, 0, 0, 99, 0}));
  EXPECT_TRUE(r.warning);
  EXPECT_FALSE(r.impliedState().has_value());
}

TEST(CanErrorReport, RestartAndBackToActiveImplyActive) {
  EXPECT_EQ(decodeCanErrorFrame(errorFrame(CAN_ERR_RESTARTED, {})).impliedState(),
            hal::CanBusState::kErrorActive);
  EXPECT_EQ(decodeCanErrorFrame(errorFrame(CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE})).impliedState(),
            hal::CanBusState::kErrorActive);
}

TEST(CanErrorReport, BusOffWinsOverOtherClassesInTheSameFrame) {
  const auto r = decodeCanErrorFrame(errorFrame(
      CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_ACK,
      {0, CAN_ERR_CRTL_RX_OVERFLOW, CAN_ERR_PROT_STUFF, CAN_ERR_PROT_LOC_ACK, 0, 0, 255, 3}));
  EXPECT_EQ(r.impliedState(), hal::CanBusState::kBusOff);
  EXPECT_TRUE(r.rx_overflow);
  EXPECT_TRUE(r.protocol);
  EXPECT_EQ(r.protocol_type, CAN_ERR_PROT_STUFF);
  EXPECT_EQ(r.protocol_location, CAN_ERR_PROT_LOC_ACK);
  EXPECT_TRUE(r.no_ack);
  EXPECT_EQ(describe(r),
            "bus-off controller: rx-overflow protocol-violation no-ack (tx 255, rx 3)");
}

TEST(CanErrorReport, CountersOnlyWhenTheFrameSaysSo) {
  // A protocol error without CAN_ERR_CNT: data[6..7] are not counters.
  const auto r =
      decodeCanErrorFrame(errorFrame(CAN_ERR_PROT, {0, 0, CAN_ERR_PROT_BIT, 0, 0, 0, 9, 9}));
  EXPECT_FALSE(r.has_counters);
  EXPECT_EQ(r.tx_error_counter, 0);
  const auto c = decodeCanErrorFrame(
      errorFrame(CAN_ERR_PROT | CAN_ERR_CNT, {0, 0, CAN_ERR_PROT_BIT, 0, 0, 0, 9, 8}));
  EXPECT_TRUE(c.has_counters);
  EXPECT_EQ(c.tx_error_counter, 9);
  EXPECT_EQ(c.rx_error_counter, 8);
}

TEST(CanErrorReport, EmptyClassIsUnspecified) {
  EXPECT_EQ(describe(decodeCanErrorFrame(errorFrame(0, {}))), "unspecified error");
}

}  // namespace
}  // namespace ssl::drivers
