# harc launch and harc bag against hostile input (issue 12): a child flooding its output,
# a planted symlink in the runtime directory, a 60 000-long depends_on chain, bags with
# corrupt timestamps and a damaged message. Bags are made by the project's own writer.
add_executable(make_hostile_bag make_hostile_bag.cpp)
target_link_libraries(make_hostile_bag PRIVATE harc::bag)
target_compile_options(make_hostile_bag PRIVATE ${HARC_WARNINGS})

add_test(NAME hostile_tools_system
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools_test.sh $<TARGET_FILE:harc>
          $<TARGET_FILE:make_hostile_bag>)
set_tests_properties(hostile_tools_system PROPERTIES LABELS system TIMEOUT 180
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
