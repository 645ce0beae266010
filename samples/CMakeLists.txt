# C programs written only against the public header: they prove the ABI is enough. The CLI also
# links the tools library (tools/: calibrate-response and merge-hdr), which is not part of the ABI.
file(GLOB AERIAL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aerial/*.c)
add_executable(aerial_cli ${AERIAL_CLI_SOURCES})
set_target_properties(aerial_cli PROPERTIES OUTPUT_NAME aerial RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(aerial_cli PRIVATE aerial aerial_tools m)
# No printf-family call takes a format that is not a string literal (a user's -o pattern
# handed to snprintf as the format would be a format-string hole): -Wformat=2 with the non-literal and security checks as
# errors, for the CLI and every sample.
set(AERIAL_SAMPLE_FORMAT_FLAGS $<$<C_COMPILER_ID:GNU,Clang>:-Wformat=2 -Werror=format-security
  -Werror=format-nonliteral>)
target_compile_options(aerial_cli PRIVATE $<$<C_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>
  ${AERIAL_SAMPLE_FORMAT_FLAGS})
install(TARGETS aerial_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Small single-file samples: samples/<name>.c → bin/sample_<name>
file(GLOB AERIAL_SAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${AERIAL_SAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(sample_${name} ${src})
  set_target_properties(sample_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(sample_${name} PRIVATE aerial m)
  target_compile_options(sample_${name} PRIVATE ${AERIAL_SAMPLE_FORMAT_FLAGS})
endforeach()
