# Licensed under the Apache License, Version 2.0 (LICENSE).
#
# What every cross build with Debian's own cross toolchain (g++-TRIPLET) and the multiarch -dev
# packages (dpkg --add-architecture ARCH) shares. Included by cmake/toolchain-TRIPLET.cmake,
# which sets first:
#   ORIENTD_CROSS_TRIPLET    the GNU triplet, also the multiarch directory (aarch64-linux-gnu)
#   ORIENTD_CROSS_PROCESSOR  CMAKE_SYSTEM_PROCESSOR (aarch64, arm)
#   ORIENTD_CROSS_QEMU       the user-mode emulator the tests run under (qemu-aarch64, qemu-arm)
#   ORIENTD_DEB_ARCH         the Debian architecture of a package built here (packaging/package.cmake)
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${ORIENTD_CROSS_PROCESSOR})
set(CMAKE_C_COMPILER ${ORIENTD_CROSS_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${ORIENTD_CROSS_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${ORIENTD_CROSS_TRIPLET})

# Headers and arch-independent CMake configs (Eigen, CLI11) live in /usr; the architecture's
# libraries in /usr/lib/TRIPLET. Programs (pkg-config, the emulator) are the build machine's.
set(CMAKE_FIND_ROOT_PATH /usr/${ORIENTD_CROSS_TRIPLET} /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/${ORIENTD_CROSS_TRIPLET}/pkgconfig:/usr/share/pkgconfig")

# Tests run through the user-mode emulator as CMake's CMAKE_CROSSCOMPILING_EMULATOR, so no binfmt
# support is needed. At run time the loader, libc and libstdc++ all come from Debian's packages
# of the architecture (libc6:ARCH, libstdc++6:ARCH in /lib/TRIPLET), as on the board: -L /.
# Not the cross toolchain's sysroot (-L /usr/TRIPLET): for arm64 its loader is libc6-arm64-cross's
# (2.36-8cross1 here) but found the multiarch libc (2.36-9+deb12u15), and with that mix every
# pthread_create hung, spinning (a two-line threaded program did too); this was the hang of every
# threaded or forking test under emulation.
find_program(ORIENTD_CROSS_EMULATOR ${ORIENTD_CROSS_QEMU} REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${ORIENTD_CROSS_EMULATOR} -L /)
