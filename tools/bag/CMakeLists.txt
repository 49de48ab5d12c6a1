# MCAP bags for `harc bag record|play|info` (written by hand from the MCAP spec: Debian 12
# packages no MCAP library). DDS-free: payloads are opaque CDR bytes.
find_package(ZLIB REQUIRED)   # crc32
# zstd chunks (rosbag2's zstd presets): Debian's libzstd-dev ships no CMake config, pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
harc_library(harc_bag ALIAS harc::bag
  SOURCES src/mcap_format.cpp src/mcap_writer.cpp src/mcap_reader.cpp src/playback.cpp
          src/zstd_chunk.cpp src/recorded_qos.cpp
  PRIVATE_DEPS ZLIB::ZLIB PkgConfig::ZSTD harc::base)

harc_test(mcap_test SOURCES test/mcap_test.cpp DEPS harc::bag)
harc_test(playback_test SOURCES test/playback_test.cpp DEPS harc::bag)
harc_test(recorded_qos_test SOURCES test/recorded_qos_test.cpp DEPS harc::bag)

# Recording throughput and playback timing of the real `harc bag` processes (docs/cli.md).
harc_benchmark(bag_bench SOURCES bench/bag_bench.cpp DEPS harc::bag harc::introspection)
if(TARGET bag_bench)
  add_dependencies(bag_bench harc)
endif()

harc_fuzzer(mcap_reader_fuzz SOURCES fuzz/mcap_reader_fuzz.cpp DEPS harc::bag CORPUS fuzz/corpus
  ARGS -max_len=16384)
