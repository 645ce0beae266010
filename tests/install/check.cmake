# The installed tree works like a system library. Installs the build into
# WORK_DIR/prefix, then, with LD_LIBRARY_PATH unset throughout:
#   1. the headers are complete: consumer.c compiles with -I<prefix>/include alone (aerial.h's
#      generated aerial/version.h is installed beside it; no -I<build>/generated);
#   2. pkg-config: the README's one-line compile `cc consumer.c $(pkg-config --cflags --libs aerial)`
#      with PKG_CONFIG_PATH=<prefix>/lib/pkgconfig, and the -I/-L/-Wl,-rpath form, each built and run;
#   3. find_package(aerial): tests/install/CMakeLists.txt configured, built and run against the prefix;
#   4. the installed `aerial` CLI runs (its $ORIGIN/../lib runtime path), also after the whole prefix
#      is moved elsewhere, and pkg-config still resolves against the moved tree (${pcfiledir}).
# The installed lib/libaerial.so.<ABI> (the SONAME) and aerial.pc's abi_version match ABI.
# Variables: BUILD_DIR, SOURCE_DIR (tests/install), WORK_DIR, C_COMPILER, PKG_CONFIG (optional: the
# pkg-config steps fail when it is missing), CLI (ON when the build installs bin/aerial), MEDIA (ON
# when the build has the media component: lib/libaerial_media.so is installed beside libaerial and
# the installed CLI writes a PNG through it, in place and moved), ABI (AERIAL_ABI_VERSION).
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(noenv ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH --unset=AERIAL_LIBRARY)

function(run what)  # run(WHAT COMMAND...): fails the test with its output unless it exits 0
  execute_process(COMMAND ${noenv} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}${err}")
  endif()
  string(STRIP "${out}" out)
  string(REGEX REPLACE "\n.*" "" first "${out}")
  message(STATUS "${what}: ok ${first}")
  set(out "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/aerial/aerial.h include/aerial/constants.h include/aerial/version.h lib/pkgconfig/aerial.pc
          lib/cmake/aerial/aerialConfig.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# the installed library carries the ABI version: lib/libaerial.so.<ABI> (its SONAME) is installed
if(ABI)
  file(GLOB soname_file ${prefix}/lib*/libaerial.so.${ABI})
  if(NOT soname_file)
    file(GLOB found ${prefix}/lib*/libaerial.so*)
    message(FATAL_ERROR
            "not installed: lib/libaerial.so.${ABI} (the SONAME for ABI ${ABI}); found: ${found}")
  endif()
  message(STATUS "installed ${soname_file}: ok")
endif()
file(MAKE_DIRECTORY ${WORK_DIR}/bin)
set(src ${SOURCE_DIR}/consumer.c)

# 1 + 2b: plain flags against the prefix only (strict C99, as a user's compile would be)
run("compile -I<prefix>/include -L<prefix>/lib -Wl,-rpath" ${C_COMPILER} -std=c99 -Wall -Wextra -Werror
    ${src} -I${prefix}/include -L${prefix}/lib -Wl,-rpath,${prefix}/lib -laerial -o ${WORK_DIR}/bin/consumer_flags)
run("run consumer (flags)" ${WORK_DIR}/bin/consumer_flags)

# 2a: pkg-config, the README's line run by the shell
if(NOT PKG_CONFIG)
  message(FATAL_ERROR "pkg-config not found (apt-get install pkg-config)")
endif()
set(pc_env PKG_CONFIG_PATH=${prefix}/lib/pkgconfig PKG_CONFIG=${PKG_CONFIG} CC=${C_COMPILER})
run("pkg-config --modversion aerial" ${CMAKE_COMMAND} -E env ${pc_env} ${PKG_CONFIG} --modversion aerial)
if(NOT out STREQUAL "${VERSION}")
  message(FATAL_ERROR "aerial.pc says version '${out}', the project is ${VERSION}")
endif()
if(ABI)
  run("pkg-config --variable=abi_version aerial" ${CMAKE_COMMAND} -E env ${pc_env} ${PKG_CONFIG}
      --variable=abi_version aerial)
  if(NOT out STREQUAL "${ABI}")
    message(FATAL_ERROR "aerial.pc says abi_version '${out}', the project's ABI is ${ABI}")
  endif()
endif()
run("compile with pkg-config" ${CMAKE_COMMAND} -E env ${pc_env} sh -c
    "cd '${WORK_DIR}/bin' && \"$CC\" '${src}' $(\"$PKG_CONFIG\" --cflags --libs aerial) -Wl,-rpath,$(\"$PKG_CONFIG\" --variable=libdir aerial) -o consumer_pc")
run("run consumer (pkg-config)" ${WORK_DIR}/bin/consumer_pc)

# 3: find_package
run("configure the find_package consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_C_COMPILER=${C_COMPILER})
run("build the find_package consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("run consumer (find_package)" ${WORK_DIR}/build/consumer)

if(MEDIA)
  file(GLOB media_lib ${prefix}/lib*/libaerial_media.so)
  if(NOT media_lib)
    message(FATAL_ERROR "not installed: lib/libaerial_media.so (the media component)")
  endif()
endif()

# 4: the installed CLI's runtime path, in place and after moving the prefix
set(sky_png --turbidity 3 --sun-zenith-deg 40 --sun-azimuth-deg 0 --size 16x8)
if(CLI)
  run("installed aerial --version" ${prefix}/bin/aerial --version)
  if(MEDIA)  # libaerial finds libaerial_media.so in its own directory (no environment variable)
    run("installed aerial sky -o PNG" ${CMAKE_COMMAND} -E env --unset=AERIAL_MEDIA_MODULE
        ${prefix}/bin/aerial sky ${sky_png} -o ${WORK_DIR}/sky.png)
  endif()
  file(RENAME ${prefix} ${WORK_DIR}/moved)
  run("moved aerial --version" ${WORK_DIR}/moved/bin/aerial --version)
  if(MEDIA)
    run("moved aerial sky -o PNG" ${CMAKE_COMMAND} -E env --unset=AERIAL_MEDIA_MODULE
        ${WORK_DIR}/moved/bin/aerial sky ${sky_png} -o ${WORK_DIR}/sky_moved.png)
  endif()
  run("compile with pkg-config against the moved prefix" ${CMAKE_COMMAND} -E env
      PKG_CONFIG_PATH=${WORK_DIR}/moved/lib/pkgconfig PKG_CONFIG=${PKG_CONFIG} CC=${C_COMPILER} sh -c
      "cd '${WORK_DIR}/bin' && \"$CC\" '${src}' $(\"$PKG_CONFIG\" --cflags --libs aerial) -Wl,-rpath,$(\"$PKG_CONFIG\" --variable=libdir aerial) -o consumer_moved")
  run("run consumer (moved prefix)" ${WORK_DIR}/bin/consumer_moved)
endif()
