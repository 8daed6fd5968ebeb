#include "io/can_bus_state.hpp"

#include <linux/can/error.h>

namespace orientd::io {

const char* to_string(CanBusState s) noexcept {
  switch (s) {
    case CanBusState::kErrorActive: return "error-active";
    case CanBusState::kErrorWarning: return "error-warning";
    case CanBusState::kErrorPassive: return "error-passive";
    case CanBusState::kBusOff: return "bus-off";
  }
  return "?";
}

std::optional<CanBusState> bus_state_from_error_frame(std::uint32_t error_class, std::uint8_t controller) noexcept {
  if (error_class & CAN_ERR_BUSOFF) return CanBusState::kBusOff;
  if (error_class & CAN_ERR_RESTARTED) return CanBusState::kErrorActive;  // the controller restarted after bus-off
  if (!(error_class & CAN_ERR_CRTL)) return std::nullopt;
  const std::uint8_t ctrl = controller;
  if (ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) return CanBusState::kErrorPassive;
  if (ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) return CanBusState::kErrorWarning;
  if (ctrl & CAN_ERR_CRTL_ACTIVE) return CanBusState::kErrorActive;  // back below the warning level
  return std::nullopt;  // buffer overflows only
}

}  // namespace orientd::io
