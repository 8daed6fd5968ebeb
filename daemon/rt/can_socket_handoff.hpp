// The output socket belongs to the output thread. When its interface failed, the supervisor
// opens a replacement (daemon/services/can_reopen.hpp) and leaves the descriptor in `fresh`; the
// output thread adopts it before its next send (one exchange, no syscall, no lock) and leaves the
// old one in `retired` for the supervisor to close. A new one is handed over only when both
// slots are empty again.
#pragma once

#include <atomic>

namespace orientd {

struct CanSocketHandoff {
  std::atomic<int> fresh{-1};
  std::atomic<int> retired{-1};
};

}  // namespace orientd
