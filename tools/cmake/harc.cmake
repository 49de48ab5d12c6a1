# Helper functions for the repeated library / component / test stanzas, so that a module's
# CMakeLists.txt lists its sources and dependencies and nothing else.

set(HARC_CMAKE_DIR ${CMAKE_CURRENT_LIST_DIR})
set(HARC_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror)

# Sanitizers instrument harc's own code (every target made by the helpers below and `harc`);
# generated IDL code and third-party libraries are linked uninstrumented, which ASan supports.
if(HARC_SANITIZE)
  list(APPEND HARC_WARNINGS -fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# harc_library(<name> [SHARED] [ALIAS ns::name] SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# A library whose public headers live in <module>/include, linked to harc::base; static unless SHARED (the
# runtime and the messages are shared: component plugins and the process must see one copy).
function(harc_library name)
  cmake_parse_arguments(A "SHARED" "ALIAS" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(A_SHARED)
    add_library(${name} SHARED ${A_SOURCES})
  else()
    add_library(${name} STATIC ${A_SOURCES})
  endif()
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(${name} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  # Every library stands on harc::base (errors, time, YAML, diagnostics).
  if(NOT name STREQUAL "harc_base")
    target_link_libraries(${name} PUBLIC harc::base)
  endif()
  target_compile_options(${name} PRIVATE ${HARC_WARNINGS})
  if(A_ALIAS)
    add_library(${A_ALIAS} ALIAS ${name})
  endif()
endfunction()

# harc_component(<registered name> SOURCES ... [DEPS ...])
# A component, built twice over one set of objects: a static library that tests and
# benchmarks link whole-archive (its HARC_REGISTER_COMPONENT line must survive linking), and
# a plugin, lib/harc/<name>.so, that `harc run <name>` loads on demand, so that a process
# maps the libraries of the components it runs and no others.
function(harc_component name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  set(target harc_component_${name})
  add_library(${target} STATIC ${A_SOURCES})
  target_link_libraries(${target} PUBLIC harc::runtime ${A_DEPS})
  target_compile_options(${target} PRIVATE ${HARC_WARNINGS})
  set_property(GLOBAL APPEND PROPERTY HARC_COMPONENT_TARGETS ${target})

  set(plugin harc_plugin_${name})
  add_library(${plugin} MODULE ${HARC_CMAKE_DIR}/component_plugin.cpp)
  target_link_libraries(${plugin} PRIVATE harc::runtime "$<LINK_LIBRARY:WHOLE_ARCHIVE,${target}>")
  target_compile_options(${plugin} PRIVATE ${HARC_WARNINGS})
  set_target_properties(${plugin} PROPERTIES
    PREFIX "" OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/harc)
  set_property(GLOBAL APPEND PROPERTY HARC_COMPONENT_PLUGINS ${plugin})
endfunction()

# harc_link_components(<target>): link every registered component into <target>
# (the container executable, and integration tests that run components in one process).
function(harc_link_components target)
  get_property(components GLOBAL PROPERTY HARC_COMPONENT_TARGETS)
  foreach(c IN LISTS components)
    target_link_libraries(${target} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${c}>")
  endforeach()
endfunction()

# harc_test(<name> SOURCES ... [DEPS ...] [LABELS ...] [COMPONENTS] [TIMEOUT s])
# A GoogleTest executable registered with ctest; COMPONENTS links every component in.
function(harc_test name)
  if(NOT HARC_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "COMPONENTS" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${HARC_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(A_COMPONENTS)
    set_property(GLOBAL APPEND PROPERTY HARC_COMPONENT_CONSUMERS ${name})
  endif()
  if(NOT A_LABELS)
    set(A_LABELS unit)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_PREFIX "${name}."
    PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endfunction()

# harc_benchmark(<name> SOURCES ... [DEPS ...] [COMPONENTS])
function(harc_benchmark name)
  if(NOT HARC_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(A "COMPONENTS" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS})
  target_compile_options(${name} PRIVATE ${HARC_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  if(A_COMPONENTS)
    set_property(GLOBAL APPEND PROPERTY HARC_COMPONENT_CONSUMERS ${name})
  endif()
endfunction()

# Called once at the end of the top-level CMakeLists: every target that asked for the
# components gets all of them, whichever directory registered them first; the `harc`
# executable gets every plugin built with it.
function(harc_finalize)
  get_property(consumers GLOBAL PROPERTY HARC_COMPONENT_CONSUMERS)
  foreach(t IN LISTS consumers)
    harc_link_components(${t})
  endforeach()
  get_property(plugins GLOBAL PROPERTY HARC_COMPONENT_PLUGINS)
  if(TARGET harc AND plugins)
    add_dependencies(harc ${plugins})
  endif()
endfunction()
