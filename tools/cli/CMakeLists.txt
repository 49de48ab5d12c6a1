# The `harc` executable: subcommands (one <name>_command.cpp each); components are plugins
# it loads by name (lib/harc/<name>.so, see tools/cmake/harc.cmake).
add_executable(harc
  main.cpp
  run_command.cpp
  stop_deadline.cpp)
target_include_directories(harc PRIVATE include)
target_link_libraries(harc PRIVATE harc::runtime)
target_compile_options(harc PRIVATE ${HARC_WARNINGS})

# Introspection, launch and bag subcommands (issue 3).
target_sources(harc PRIVATE topic_command.cpp bag_command.cpp launch_command.cpp node_command.cpp param_command.cpp)
# The rest of the ROS 2 command line (issue 17).
target_sources(harc PRIVATE service_command.cpp interface_command.cpp)
target_sources(harc PRIVATE security_command.cpp deploy_command.cpp agent_command.cpp launch_agents.cpp)
target_link_libraries(harc PRIVATE harc::introspection harc::launch harc::bag)

# Bash completion (subcommands, live topics, services and nodes).
install(FILES completion/harc.bash DESTINATION share/bash-completion/completions RENAME harc
        COMPONENT bridge)
