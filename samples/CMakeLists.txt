# C programs written only against the public header: they prove the ABI is enough. The CLI also
# links the tools library (tools/: calibrate-response and merge-hdr), which is not part of the ABI.
# The CLI is linked twice from one set of objects: bin/aerial for the build tree (runpath
# $ORIGIN/.., the build folder's libaerial) and the installed one, linked with its install
# runpath ($ORIGIN/../lib) from the start, so that no runpath is rewritten at install (CMake pads
# a runpath it will rewrite with a trailing ':', an empty entry: the working directory).
file(GLOB AERIAL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aerial/*.c)
add_library(aerial_cli_objects OBJECT ${AERIAL_CLI_SOURCES})
target_link_libraries(aerial_cli_objects PRIVATE aerial aerial_tools)
# No printf-family call takes a format that is not a string literal (a user's -o pattern
# handed to snprintf as the format would be a format-string hole): -Wformat=2 with the non-literal and security checks as
# errors, for the CLI and every sample.
set(AERIAL_SAMPLE_FORMAT_FLAGS $<$<C_COMPILER_ID:GNU,Clang>:-Wformat=2 -Werror=format-security
  -Werror=format-nonliteral>)
target_compile_options(aerial_cli_objects PRIVATE $<$<C_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>
  ${AERIAL_SAMPLE_FORMAT_FLAGS})
add_executable(aerial_cli $<TARGET_OBJECTS:aerial_cli_objects>)
set_target_properties(aerial_cli PROPERTIES OUTPUT_NAME aerial RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(aerial_cli PRIVATE aerial aerial_tools m)
add_executable(aerial_cli_installed $<TARGET_OBJECTS:aerial_cli_objects>)
set_target_properties(aerial_cli_installed PROPERTIES OUTPUT_NAME aerial
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/install-bin BUILD_WITH_INSTALL_RPATH ON)
target_link_libraries(aerial_cli_installed PRIVATE aerial aerial_tools m)
install(TARGETS aerial_cli_installed RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Small single-file samples: samples/<name>.c → bin/sample_<name>
file(GLOB AERIAL_SAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${AERIAL_SAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(sample_${name} ${src})
  set_target_properties(sample_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(sample_${name} PRIVATE aerial m)
  target_compile_options(sample_${name} PRIVATE ${AERIAL_SAMPLE_FORMAT_FLAGS})
endforeach()
