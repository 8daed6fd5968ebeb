// The controller state read from error frames as the kernel writes them (linux/can/error.h).
#include "io/can_bus_state.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

using namespace orientd::io;

namespace {
std::uint8_t ctrl(unsigned bits) { return static_cast<std::uint8_t>(bits); }
}  // namespace

TEST(CanBusState, EachControllerReportGivesItsState) {
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_BUSOFF, ctrl(0)), CanBusState::kBusOff);
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_CRTL, ctrl(CAN_ERR_CRTL_TX_PASSIVE)), CanBusState::kErrorPassive);
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_CRTL, ctrl(CAN_ERR_CRTL_RX_PASSIVE)), CanBusState::kErrorPassive);
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_CRTL, ctrl(CAN_ERR_CRTL_TX_WARNING)), CanBusState::kErrorWarning);
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_CRTL, ctrl(CAN_ERR_CRTL_RX_WARNING)), CanBusState::kErrorWarning);
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_CRTL, ctrl(CAN_ERR_CRTL_ACTIVE)), CanBusState::kErrorActive);
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_RESTARTED, ctrl(0)), CanBusState::kErrorActive);
  // The worse report wins when one frame carries several.
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_CRTL | CAN_ERR_BUSOFF, ctrl(CAN_ERR_CRTL_TX_WARNING)), CanBusState::kBusOff);
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_CRTL, ctrl(CAN_ERR_CRTL_TX_WARNING | CAN_ERR_CRTL_TX_PASSIVE)),
            CanBusState::kErrorPassive);
}

TEST(CanBusState, ReportsWithoutAStateSayNothing) {
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_PROT, ctrl(0)), std::nullopt);   // a protocol violation
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_ACK, ctrl(0)), std::nullopt);    // nobody acknowledged
  EXPECT_EQ(bus_state_from_error_frame(CAN_ERR_CRTL, ctrl(CAN_ERR_CRTL_RX_OVERFLOW)), std::nullopt);
  EXPECT_EQ(bus_state_from_error_frame(0, ctrl(0xFF)), std::nullopt);  // data[1] is read only with CAN_ERR_CRTL
}

TEST(CanBusState, NamesAreTheKernelsWords) {
  EXPECT_STREQ(to_string(CanBusState::kErrorActive), "error-active");
  EXPECT_STREQ(to_string(CanBusState::kErrorPassive), "error-passive");
  EXPECT_STREQ(to_string(CanBusState::kBusOff), "bus-off");
}
