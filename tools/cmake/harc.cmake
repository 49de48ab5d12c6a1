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

# Fuzzing (tools/run-fuzzers): a separate build with clang, where every harc target is
# compiled with libFuzzer's coverage instrumentation and ASan + UBSan, and harc_fuzzer()
# targets are linked with libFuzzer's main. GCC (the main compiler) has no libFuzzer.
if(HARC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HARC_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), "
                        "not ${CMAKE_CXX_COMPILER_ID}: see tools/run-fuzzers")
  endif()
  list(APPEND HARC_WARNINGS -fsanitize=fuzzer-no-link,address,undefined
       -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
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

# harc_link_components(<target> [<component> ...]): link the named registered components
# (`harc_component` names, e.g. can_bridge) into <target> whole-archive, so that their
# HARC_REGISTER_COMPONENT lines survive linking; with no names, every registered component
# (what the container executable did before components became plugins). The link is made in
# harc_finalize(), so a component may be registered by a directory processed later; a name
# that no directory registered is an error there.
function(harc_link_components target)
  if(ARGN)
    set_property(TARGET ${target} APPEND PROPERTY HARC_LINKED_COMPONENTS ${ARGN})
  else()
    set_property(TARGET ${target} PROPERTY HARC_LINKED_COMPONENTS_ALL TRUE)
  endif()
  set_property(GLOBAL APPEND PROPERTY HARC_COMPONENT_CONSUMERS ${target})
endfunction()

# harc_internal_executable(<name> <dir> SOURCES ... [DEPS ...] [COMPONENTS ...]), internal:
# what test, benchmark and fuzzer executables share: the target, its libraries, the warnings,
# the output folder <build>/<dir> and the components it links (harc_link_components).
function(harc_internal_executable name dir)
  cmake_parse_arguments(E "" "" "SOURCES;DEPS;COMPONENTS" ${ARGN})
  add_executable(${name} ${E_SOURCES})
  target_link_libraries(${name} PRIVATE ${E_DEPS})
  target_compile_options(${name} PRIVATE ${HARC_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${dir})
  if(E_COMPONENTS)
    harc_link_components(${name} ${E_COMPONENTS})
  endif()
endfunction()

# harc_test(<name> SOURCES ... [DEPS ...] [LABELS ...] [COMPONENTS <component> ...] [TIMEOUT s])
# A GoogleTest executable registered with ctest. COMPONENTS names the components the test runs
# in its own process (`Container::add("can_bridge")` needs `COMPONENTS can_bridge`); each is
# linked whole-archive, and no others.
function(harc_test name)
  if(NOT HARC_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;DEPS;LABELS;COMPONENTS" ${ARGN})
  harc_internal_executable(${name} tests SOURCES ${A_SOURCES}
    DEPS ${A_DEPS} GTest::gtest GTest::gmock GTest::gtest_main COMPONENTS ${A_COMPONENTS})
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

# harc_benchmark(<name> SOURCES ... [DEPS ...] [COMPONENTS <component> ...])
# COMPONENTS as for harc_test.
function(harc_benchmark name)
  if(HARC_BUILD_BENCHMARKS)
    harc_internal_executable(${name} bench ${ARGN})
  endif()
endfunction()

# harc_fuzzer(<name> SOURCES ... [DEPS ...] [CORPUS dir] [ARGS ...])
# A libFuzzer target (LLVMFuzzerTestOneInput, no main), built only with -DHARC_FUZZ=ON (clang)
# as fuzz/<name>. tools/run-fuzzers builds and runs every one for a bounded time from the
# repository root (a fuzzer may read deploy/ files), with the seed inputs in CORPUS (relative to
# the current source dir; optional) and the extra libFuzzer ARGS (e.g. -max_len=4096).
function(harc_fuzzer name)
  cmake_parse_arguments(A "" "CORPUS" "SOURCES;DEPS;ARGS" ${ARGN})
  if(NOT HARC_FUZZ)
    return()
  endif()
  harc_internal_executable(${name} fuzz SOURCES ${A_SOURCES} DEPS ${A_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(corpus "")
  if(A_CORPUS)
    get_filename_component(corpus ${A_CORPUS} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    if(NOT IS_DIRECTORY ${corpus})
      message(FATAL_ERROR "harc_fuzzer(${name}): CORPUS ${corpus} is not a directory")
    endif()
  endif()
  list(JOIN A_ARGS " " args)
  # One line per fuzzer, tab-separated: name, binary, seed corpus ("" if none), libFuzzer args.
  set_property(GLOBAL APPEND_STRING PROPERTY HARC_FUZZER_MANIFEST
               "${name}\t$<TARGET_FILE:${name}>\t${corpus}\t${args}\n")
  set_property(GLOBAL APPEND PROPERTY HARC_FUZZERS ${name})
endfunction()

# Called once at the end of the top-level CMakeLists: every target that asked for components
# (harc_link_components, harc_test/harc_benchmark COMPONENTS) gets the ones it named, whichever
# directory registered them; the `harc` executable links none and depends on every plugin, so
# that `harc run NAME` finds NAME's plugin after any build of `harc`.
function(harc_finalize)
  get_property(components GLOBAL PROPERTY HARC_COMPONENT_TARGETS)
  get_property(consumers GLOBAL PROPERTY HARC_COMPONENT_CONSUMERS)
  list(REMOVE_DUPLICATES consumers)
  foreach(t IN LISTS consumers)
    get_property(all TARGET ${t} PROPERTY HARC_LINKED_COMPONENTS_ALL)
    get_property(names TARGET ${t} PROPERTY HARC_LINKED_COMPONENTS)
    if(all)
      set(wanted ${components})
    else()
      set(wanted "")
      list(REMOVE_DUPLICATES names)
      foreach(n IN LISTS names)
        if(NOT "harc_component_${n}" IN_LIST components)
          list(TRANSFORM components REPLACE "^harc_component_" "" OUTPUT_VARIABLE known)
          list(JOIN known ", " known)
          message(FATAL_ERROR "${t}: COMPONENTS names '${n}', which no harc_component() "
                              "registered in this configuration (registered: ${known})")
        endif()
        list(APPEND wanted harc_component_${n})
      endforeach()
    endif()
    foreach(c IN LISTS wanted)
      target_link_libraries(${t} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${c}>")
    endforeach()
  endforeach()
  get_property(plugins GLOBAL PROPERTY HARC_COMPONENT_PLUGINS)
  if(TARGET harc AND plugins)
    add_dependencies(harc ${plugins})
  endif()
  # Fuzz builds: `harc_fuzzers` builds every fuzzer; fuzz/fuzzers.tsv lists them for
  # tools/run-fuzzers.
  get_property(fuzzers GLOBAL PROPERTY HARC_FUZZERS)
  if(HARC_FUZZ)
    get_property(manifest GLOBAL PROPERTY HARC_FUZZER_MANIFEST)
    file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fuzz/fuzzers.tsv CONTENT "${manifest}")
    add_custom_target(harc_fuzzers DEPENDS ${fuzzers})
  endif()
endfunction()
