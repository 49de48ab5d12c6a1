# Install layout and Debian packages (issue 16 item 5); included last from the top-level
# CMakeLists, when every target exists.
#
#   <prefix>/bin/harc, bin/<tools>       executables, RPATH $ORIGIN/../lib
#   <prefix>/lib/libharc_*.so            the shared core (base, security, msgs, runtime)
#   <prefix>/lib/harc/<component>.so     component plugins, found by the plugin loader as
#                                        <dir of harc>/../lib/harc (plugin_loader.cpp)
#   <prefix>/share/harc/...              data, laid out as in the source tree, so that the
#                                        components' defaults (harc::data_path) resolve alike
#
# Two install components, one Debian package each: `bridge` -> harc-bridge (what a BeagleBone
# needs: runtime, `harc`, CAN and UR bridges, the walker and UR simulators, device files and
# deployments) and `full` -> harc (every other component, tool, model and map; depends on
# harc-bridge). In the bridge profile every plugin is `bridge`, and the full profile's data
# (behaviour maps, cells, models) is left out.
#   cmake --install build --component bridge --prefix P
#   (cd build && cpack -G DEB)

# A build tree looks like an install tree to harc::data_root(): <build>/share/harc is a link
# to the source tree, so that build/bin/harc finds deploy/ and the models from any directory.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share)
file(CREATE_LINK ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/share/harc SYMBOLIC)

set(harc_bridge_plugins can_bridge ur_bridge walker_can_sim ur_sim demo_talker demo_listener)
set(harc_bridge_programs harc)
set(harc_full_programs
    walker_behaviour_map walker_scenario walker_user_walk planner_scenario
    skeleton_generate skeleton_train skeleton_evaluate skeleton_ablation skeleton_plot
    semantic_campus_generate semantic_ground_truth semantic_baseline_evaluate
    semantic_prior_train semantic_prior_predict semantic_prior_evaluate)

# bridge, or full unless this is the bridge profile.
function(harc_package_component bridge_member out)
  if(bridge_member OR HARC_PROFILE STREQUAL "bridge")
    set(${out} bridge PARENT_SCOPE)
  else()
    set(${out} full PARENT_SCOPE)
  endif()
endfunction()

install(TARGETS harc_base harc_security harc_msgs harc_runtime
        LIBRARY DESTINATION lib COMPONENT bridge)
set_target_properties(harc_base harc_security harc_msgs harc_runtime
                      PROPERTIES INSTALL_RPATH "$ORIGIN")

foreach(program IN LISTS harc_bridge_programs harc_full_programs)
  if(NOT TARGET ${program})
    continue()  # not in this profile
  endif()
  set(member FALSE)
  if(program IN_LIST harc_bridge_programs)
    set(member TRUE)
  endif()
  harc_package_component(${member} component)
  set_target_properties(${program} PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
  install(TARGETS ${program} RUNTIME DESTINATION bin COMPONENT ${component})
endforeach()

get_property(harc_plugins GLOBAL PROPERTY HARC_COMPONENT_PLUGINS)
foreach(plugin IN LISTS harc_plugins)
  get_target_property(name ${plugin} OUTPUT_NAME)
  set(member FALSE)
  if(name IN_LIST harc_bridge_plugins)
    set(member TRUE)
  endif()
  harc_package_component(${member} component)
  set_target_properties(${plugin} PROPERTIES INSTALL_RPATH "$ORIGIN/..")
  install(TARGETS ${plugin} LIBRARY DESTINATION lib/harc COMPONENT ${component})
endforeach()

# Data. The bridge gets the device files, deployments, parameters and floor maps (the walker
# simulator's world); the full package the behavioural maps, work cells, Foxglove layout and
# the trained models and semantic maps the full components default to.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/deploy/ DESTINATION share/harc/deploy COMPONENT bridge
        PATTERN "behaviour" EXCLUDE PATTERN "cells" EXCLUDE PATTERN "foxglove" EXCLUDE)
if(HARC_PROFILE STREQUAL "full")
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/deploy/maps/behaviour
          DESTINATION share/harc/deploy/maps COMPONENT full)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/deploy/cells ${CMAKE_SOURCE_DIR}/deploy/foxglove
          DESTINATION share/harc/deploy COMPONENT full)
  foreach(models skeleton_forecaster/models semantic_prior/models semantic_prior/maps)
    get_filename_component(parent components/${models} DIRECTORY)
    install(DIRECTORY ${CMAKE_SOURCE_DIR}/components/${models}
            DESTINATION share/harc/${parent} COMPONENT full)
  endforeach()
endif()

# --- Debian packages (CPack) -------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME harc)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "harc maintainers <harc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "harc: human-aware robotics components on Fast DDS")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
if(HARC_PROFILE STREQUAL "bridge")
  set(CPACK_COMPONENTS_ALL bridge)
else()
  set(CPACK_COMPONENTS_ALL bridge full)
endif()
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_BRIDGE_PACKAGE_NAME harc-bridge)
set(CPACK_DEBIAN_BRIDGE_DESCRIPTION
    "harc bridge profile: runtime, harc command line, CAN and UR bridges, simulators")
set(CPACK_DEBIAN_FULL_PACKAGE_NAME harc)
set(CPACK_DEBIAN_FULL_DESCRIPTION
    "harc full: walker arbitration, semantic priors, skeleton forecaster, planner, tools")
set(CPACK_DEBIAN_FULL_PACKAGE_DEPENDS "harc-bridge (= ${PROJECT_VERSION})")
# Library dependencies from dpkg-shlibdeps (dpkg-dev); harc's own libraries, which the full
# package takes from harc-bridge, are looked up in the bridge component's staging folder.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
