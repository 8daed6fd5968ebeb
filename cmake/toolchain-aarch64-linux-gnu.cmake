# Cross-compiling for arm64 (aarch64) with Debian's own cross toolchain (g++-aarch64-linux-gnu)
# and the arm64 -dev packages of the multiarch tree (dpkg --add-architecture arm64;
# scripts/install-deps --arch arm64 installs both). Tests run through qemu-aarch64 (user-mode
# emulation, as CMake's CMAKE_CROSSCOMPILING_EMULATOR), so no binfmt support is needed.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# Headers and arch-independent CMake configs (Eigen, CLI11) live in /usr; arm64 libraries in
# /usr/lib/aarch64-linux-gnu. Programs (pkg-config, the emulator) are the build machine's.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /usr)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")

# At run time (tests under qemu-aarch64) the loader, libc and libstdc++ all come from Debian's
# arm64 packages (libc6:arm64, libstdc++6:arm64 in /lib/aarch64-linux-gnu), as on the board:
# -L /. Not the cross toolchain's sysroot (-L /usr/aarch64-linux-gnu): its loader is
# libc6-arm64-cross's (2.36-8cross1 here) but found the multiarch libc (2.36-9+deb12u15), and
# with that mix every pthread_create hung, spinning (a two-line threaded program did too); this
# was the hang of every threaded or forking test under emulation.
find_program(ORIENTD_QEMU_AARCH64 qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${ORIENTD_QEMU_AARCH64} -L /)

# The Debian architecture of a package built here (packaging/package.cmake; dpkg's own is amd64).
set(ORIENTD_DEB_ARCH arm64)
