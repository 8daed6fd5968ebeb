// The CPU's spin-wait hint (x86 pause, AArch64 yield) for busy-wait loops: it lowers the rate at
// which a spinning core re-reads a contended cache line, and its power. Not a sleep: it never
// enters the kernel.
#pragma once

namespace orientd {

inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace orientd
