// The CAN controller's error state as its error frames report it (linux/can/error.h): a node
// whose error counters pass 96 warns, past 127 it is error-passive (it may no longer signal
// errors actively, and its frames wait behind every error-active node's), past 255 transmit
// errors it is bus-off and sends nothing until the controller restarts (the kernel's
// `restart-ms`, or `ip link set canX type can restart`). The kernel reports each change as an
// error frame on every socket that asked for them; this is the pure reading of one such frame.
#pragma once

#include <cstdint>
#include <optional>

namespace orientd::io {

enum class CanBusState : std::uint8_t { kErrorActive = 0, kErrorWarning = 1, kErrorPassive = 2, kBusOff = 3 };

const char* to_string(CanBusState s) noexcept;

// The state one error frame reports, or nothing when it reports none (a protocol or ACK error
// alone says nothing about the counters). `error_class` is the frame's ID without CAN_ERR_FLAG,
// `controller` its data[1] (the controller's status bits, CAN_ERR_CRTL_*).
std::optional<CanBusState> bus_state_from_error_frame(std::uint32_t error_class, std::uint8_t controller) noexcept;

}  // namespace orientd::io
