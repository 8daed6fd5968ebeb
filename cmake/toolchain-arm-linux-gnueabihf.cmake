# Licensed under the Apache License, Version 2.0 (LICENSE).
#
# Cross-compiling for 32-bit ARM (armhf: ARMv7-A, hard float) with Debian's cross toolchain
# (g++-arm-linux-gnueabihf) and the armhf -dev packages of the multiarch tree
# (dpkg --add-architecture armhf; libtomlplusplus-dev:armhf libsystemd-dev:armhf
# libgpiod-dev:armhf libgtest-dev:armhf libc6:armhf libstdc++6:armhf). Not installed by
# scripts/install-deps and not in the test run: docs/board-bringup.md says what was checked.
#   cmake -S . -B build/armhf -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-linux-gnueabihf.cmake -DCMAKE_BUILD_TYPE=Release -DORIENTD_WERROR=ON -DORIENTD_BENCH=OFF
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)

# Headers and arch-independent CMake configs (Eigen, CLI11) live in /usr; armhf libraries in
# /usr/lib/arm-linux-gnueabihf. Programs (pkg-config, the emulator) are the build machine's.
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/arm-linux-gnueabihf/pkgconfig:/usr/share/pkgconfig")

# At run time (tests under qemu-arm) the loader and libraries are Debian's armhf packages'
# (/lib/arm-linux-gnueabihf), not the cross toolchain's sysroot: -L /, as for arm64
# (cmake/toolchain-aarch64-linux-gnu.cmake says why).
find_program(ORIENTD_QEMU_ARM qemu-arm REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${ORIENTD_QEMU_ARM} -L /)

# The Debian architecture of a package built here (packaging/package.cmake; dpkg's own is amd64).
set(ORIENTD_DEB_ARCH armhf)
