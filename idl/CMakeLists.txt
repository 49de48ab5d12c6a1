# The message contract. Every IDL file here is compiled with fastddsgen -typeobject into the
# build tree at build time (nothing generated is committed) and exposed as harc::msgs.
set(HARC_IDL_FILES common system walker can semantic skeleton manipulator)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${gen_dir}/harc/msg)
set(idl_paths "")
foreach(stem IN LISTS HARC_IDL_FILES)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${stem}.idl)
endforeach()

# fastddsgen also rewrites the code of every file an IDL includes, so the files are generated
# one after another by a single command (parallel runs would race on the shared outputs).
set(generated_sources "")
set(fastddsgen_outputs "")
set(fastddsgen_commands "")
set(domains_inc "")
foreach(stem IN LISTS HARC_IDL_FILES)
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/${stem}.idl)
  list(APPEND fastddsgen_outputs
       ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx ${gen_dir}/${stem}TypeObject.cxx
       ${gen_dir}/${stem}.h ${gen_dir}/${stem}PubSubTypes.h ${gen_dir}/${stem}TypeObject.h)
  list(APPEND fastddsgen_commands
       COMMAND ${FASTDDSGEN} -typeobject -replace -cs -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl})
  add_custom_command(
    OUTPUT ${gen_dir}/harc/msg/${stem}.hpp ${gen_dir}/${stem}_registry.cpp
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_msg_headers.py
            --idl ${idl} --include-dir ${gen_dir} --registry-cpp ${gen_dir}/${stem}_registry.cpp
    DEPENDS ${idl} ${CMAKE_CURRENT_SOURCE_DIR}/gen_msg_headers.py
            ${CMAKE_CURRENT_SOURCE_DIR}/ros2_interfaces.py
    COMMENT "harc message glue for ${stem}.idl"
    VERBATIM)
  list(APPEND generated_sources ${gen_dir}/harc/msg/${stem}.hpp ${gen_dir}/${stem}_registry.cpp)
  string(APPEND domains_inc "HARC_IDL_DOMAIN(${stem})\n")
endforeach()
foreach(stem IN LISTS HARC_IDL_FILES)
  list(APPEND fastddsgen_commands
       COMMAND ${CMAKE_COMMAND} -DFILE=${gen_dir}/${stem}.cxx -P ${CMAKE_CURRENT_SOURCE_DIR}/strip_constructor_registration.cmake)
endforeach()
add_custom_command(
  OUTPUT ${fastddsgen_outputs}
  ${fastddsgen_commands}
  DEPENDS ${idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/strip_constructor_registration.cmake
  COMMENT "fastddsgen ${HARC_IDL_FILES}"
  VERBATIM)
list(APPEND generated_sources ${fastddsgen_outputs})
file(CONFIGURE OUTPUT ${gen_dir}/harc_idl_domains.inc CONTENT "${domains_inc}")

# The generated code alone, without compiling it: what tools/lint needs for clang-tidy.
add_custom_target(harc_msgs_generated DEPENDS ${generated_sources})
add_library(harc_msgs SHARED ${generated_sources} src/type_registry.cpp)
add_library(harc::msgs ALIAS harc_msgs)
target_include_directories(harc_msgs SYSTEM PUBLIC ${gen_dir})
target_include_directories(harc_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(harc_msgs PUBLIC fastrtps fastcdr)
# Generated code is not ours to keep warning-free; it is compiled without -Werror.
target_compile_options(harc_msgs PRIVATE -w)
