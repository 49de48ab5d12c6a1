cmake_minimum_required(VERSION 3.25)
project(harc VERSION 0.1.0 LANGUAGES CXX)

# Build profiles: `full` (NUC and development) builds everything; `bridge` (BeagleBone)
# builds the runtime, the bridges and the command line with nothing but Fast DDS and yaml-cpp.
set(HARC_PROFILE "full" CACHE STRING "Build profile: full | bridge")
set_property(CACHE HARC_PROFILE PROPERTY STRINGS full bridge)
if(NOT HARC_PROFILE MATCHES "^(full|bridge)$")
  message(FATAL_ERROR "HARC_PROFILE must be 'full' or 'bridge', got '${HARC_PROFILE}'")
endif()
option(HARC_BUILD_TESTS "Build unit, integration and system tests" ON)
option(HARC_BUILD_BENCHMARKS "Build benchmarks (tests/bench)" ON)
option(HARC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(HARC_FUZZ "Build the libFuzzer targets, clang only (tools/run-fuzzers)" OFF)
# ZeroMQ only where compatibility with the old BeagleBone services (or the benchmark against
# them) is wanted; the bridge profile leaves it out by default.
if(HARC_PROFILE STREQUAL "bridge")
  option(HARC_ZMQ "Build the ZeroMQ compatibility facades (libzmq/cppzmq)" OFF)
else()
  option(HARC_ZMQ "Build the ZeroMQ compatibility facades (libzmq/cppzmq)" ON)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# compile_commands.json, for clang-tidy (tools/lint) and editors.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/tools/cmake)
include(harc)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(FASTDDSGEN fastddsgen REQUIRED)
if(HARC_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(HARC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(HARC_ZMQ)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)
endif()
if(HARC_PROFILE STREQUAL "full")
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(bridges)
add_subdirectory(tools)
if(HARC_BUILD_TESTS OR HARC_BUILD_BENCHMARKS)
  add_subdirectory(tests)
endif()

# Style that enforces itself (tools/lint): `ctest -L lint`. lint_format checks every tracked
# C++ file against .clang-format, lint_tidy runs .clang-tidy over the production code with this
# build's compile_commands.json. A missing clang-format / clang-tidy skips (exit 77).
if(HARC_BUILD_TESTS)
  add_test(NAME lint_format COMMAND ${CMAKE_SOURCE_DIR}/tools/lint --format)
  add_test(NAME lint_tidy COMMAND ${CMAKE_SOURCE_DIR}/tools/lint --tidy ${CMAKE_BINARY_DIR})
  set_tests_properties(lint_format lint_tidy PROPERTIES LABELS lint SKIP_RETURN_CODE 77)
  set_tests_properties(lint_format PROPERTIES TIMEOUT 120)
  set_tests_properties(lint_tidy PROPERTIES TIMEOUT 900)
endif()

# Links each test and benchmark with the components it names (COMPONENTS) and makes `harc`
# depend on every component plugin; last, so that every component is registered by now
# (see tools/cmake/harc.cmake).
if(COMMAND harc_finalize)
  harc_finalize()
endif()

# Install rules and Debian packages (cmake --install, cpack -G DEB): docs/deploy.md "Packages".
include(${CMAKE_SOURCE_DIR}/tools/packaging/packaging.cmake)
