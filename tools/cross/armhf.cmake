# Cross-compiling harc for 32-bit ARM (armhf: the BeagleBone's Cortex-A8, Debian's
# arm-linux-gnueabihf) with Debian 12's cross toolchain and multiarch -dev packages
# (docs/deploy.md, "BeagleBone build"; tools/cross/build-armhf configures and builds the
# bridge profile with it). Not part of CI.
#
#   dpkg --add-architecture armhf && apt-get update
#   apt-get install crossbuild-essential-armhf qemu-user qemu-user-binfmt <the :armhf -devs>
#   cmake -S . -B build-armhf -G Ninja -DHARC_PROFILE=bridge \
#         -DCMAKE_TOOLCHAIN_FILE=tools/cross/armhf.cmake
#
# Libraries and CMake packages come from /usr/lib/arm-linux-gnueabihf (multiarch), headers
# from /usr/include; programs (fastddsgen, python3) run on the build machine. Test
# executables run under qemu-arm (CMAKE_CROSSCOMPILING_EMULATOR), so gtest_discover_tests
# and ctest work from the build machine; the armhf loader and libraries are the multiarch
# ones (libc6:armhf), found by qemu at their host paths.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(HARC_CROSS_TRIPLET arm-linux-gnueabihf)

set(CMAKE_C_COMPILER ${HARC_CROSS_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${HARC_CROSS_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${HARC_CROSS_TRIPLET})
# GCC notes on ARM that passing some iterators changed ABI in GCC 7.1 (-Wpsabi): every object
# here and in Debian's armhf libraries is built by GCC >= 7, so the note is noise.
set(CMAKE_CXX_FLAGS_INIT -Wno-psabi)

# CMAKE_LIBRARY_ARCHITECTURE alone points find_library and find_package at
# /usr/lib/arm-linux-gnueabihf (never the build machine's /usr/lib/x86_64-linux-gnu), and the
# Multi-Arch "same" -dev packages share /usr/include: no sysroot is needed.

# pkg-config (libzstd) must read the armhf .pc files, not the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${HARC_CROSS_TRIPLET}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

find_program(HARC_QEMU_ARM qemu-arm)
if(HARC_QEMU_ARM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${HARC_QEMU_ARM})
endif()
