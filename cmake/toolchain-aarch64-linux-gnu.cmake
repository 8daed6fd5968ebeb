# Licensed under the Apache License, Version 2.0 (LICENSE).
#
# Cross-compiling for arm64 (aarch64) with Debian's own cross toolchain (g++-aarch64-linux-gnu)
# and the arm64 -dev packages of the multiarch tree; scripts/install-deps installs both. Tests run
# under qemu-aarch64. The rest is cmake/debian-cross.cmake.
set(ORIENTD_CROSS_TRIPLET aarch64-linux-gnu)
set(ORIENTD_CROSS_PROCESSOR aarch64)
set(ORIENTD_CROSS_QEMU qemu-aarch64)
set(ORIENTD_DEB_ARCH arm64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
