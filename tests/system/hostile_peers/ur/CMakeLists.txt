# The UR bridge against a hand-written fake controller and External Control intruders: one
# ctest entry (the cases spawn `harc run ur_bridge` and must not share the machine with
# other process tests), ~25 s in all.
if(NOT HARC_BUILD_TESTS)
  return()
endif()
harc_internal_executable(ur_bridge_hostile_test tests SOURCES ur_bridge_hostile_test.cpp
  DEPS GTest::gtest GTest::gtest_main)
target_compile_definitions(ur_bridge_hostile_test PRIVATE HARC_BINARY="$<TARGET_FILE:harc>")
add_dependencies(ur_bridge_hostile_test harc harc_plugin_ur_bridge)
add_test(NAME ur_bridge_hostile COMMAND ur_bridge_hostile_test)
set_tests_properties(ur_bridge_hostile PROPERTIES
  LABELS system RUN_SERIAL TRUE TIMEOUT 120 WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
