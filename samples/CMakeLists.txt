# C programs written only against the public header: they prove the ABI is enough.
file(GLOB AERIAL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aerial/*.c)
add_executable(aerial_cli ${AERIAL_CLI_SOURCES})
set_target_properties(aerial_cli PROPERTIES OUTPUT_NAME aerial RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(aerial_cli PRIVATE aerial m)
target_compile_options(aerial_cli PRIVATE $<$<C_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)
install(TARGETS aerial_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Small single-file samples: samples/<name>.c → bin/sample_<name>
file(GLOB AERIAL_SAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${AERIAL_SAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(sample_${name} ${src})
  set_target_properties(sample_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  target_link_libraries(sample_${name} PRIVATE aerial m)
endforeach()
