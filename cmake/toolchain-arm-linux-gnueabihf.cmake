# Licensed under the Apache License, Version 2.0 (LICENSE).
#
# Cross-compiling for 32-bit ARM (armhf: ARMv7-A, hard float) with Debian's cross toolchain
# (g++-arm-linux-gnueabihf) and the armhf -dev packages of the multiarch tree
# (dpkg --add-architecture armhf; libtomlplusplus-dev:armhf libsystemd-dev:armhf
# libgpiod-dev:armhf libgtest-dev:armhf libc6:armhf libstdc++6:armhf). Not installed by
# scripts/install-deps and not in the test run: docs/board-bringup.md says what was checked.
# Tests run under qemu-arm. The rest is cmake/debian-cross.cmake.
#   cmake -S . -B build/armhf -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-linux-gnueabihf.cmake -DCMAKE_BUILD_TYPE=Release -DORIENTD_WERROR=ON -DORIENTD_BENCH=OFF
set(ORIENTD_CROSS_TRIPLET arm-linux-gnueabihf)
set(ORIENTD_CROSS_PROCESSOR arm)
set(ORIENTD_CROSS_QEMU qemu-arm)
set(ORIENTD_DEB_ARCH armhf)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
