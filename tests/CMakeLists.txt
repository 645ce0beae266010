# Test registration. Drop a file in and it is built and registered:
#   tests/cpp/<name>_test.cpp   GoogleTest unit test of core (links aerial_core)
#   tests/capi/<name>_test.cpp  GoogleTest test of the C ABI (links only libaerial)
#   tests/c/<name>_test.c       plain C test of the C ABI (exit 0 = pass)
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Every test has a TIMEOUT (ctest.every_test_has_a_timeout checks the whole build tree): this
# default, set at the end of this file on each test that has none, is ample for every test of a
# Release build on a loaded 2-core machine; a test that needs longer sets its own TIMEOUT beside
# its add_test, saying why (none does). A hung test then fails by itself, long before CI's own
# limit. Sanitizer builds (AERIAL_SANITIZE: ASan/UBSan, TSan) run the same tests several times
# slower, the CLI tests and the fuzz regression runs most: their default is 4 times as long.
set(AERIAL_TEST_TIMEOUT_S 300 CACHE STRING "default ctest TIMEOUT (seconds) of the tests")
if(AERIAL_SANITIZE)
  math(EXPR AERIAL_TEST_TIMEOUT_S "${AERIAL_TEST_TIMEOUT_S} * 4")
endif()
# A GoogleTest test that calls GTEST_SKIP() exits 0 and prints "[  SKIPPED ] Suite.Name": ctest
# reports it as skipped, not passed (.ci/skips.py lists and judges every skip in CI).
set(AERIAL_GTEST_SKIP_REGEX "  SKIPPED ] ")

# Programs that link the core statically (aerial_core) are not next to the media component
# (libaerial_media.so, in the build folder beside libaerial): AERIAL_MEDIA_MODULE names it for them.
set(AERIAL_TEST_MEDIA_ENV)
if(TARGET aerial_media)
  set(AERIAL_TEST_MEDIA_ENV "AERIAL_MEDIA_MODULE=${PROJECT_BINARY_DIR}/libaerial_media.so")
endif()

function(aerial_add_gtest src link)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${link} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE AERIAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             AERIAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(link STREQUAL "aerial_core" AND AERIAL_TEST_MEDIA_ENV)
    add_dependencies(${name} aerial_media)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cpp"
                         ENVIRONMENT "${AERIAL_TEST_MEDIA_ENV}" TIMEOUT ${AERIAL_TEST_TIMEOUT_S}
                         SKIP_REGULAR_EXPRESSION "${AERIAL_GTEST_SKIP_REGEX}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cpp"
                         TIMEOUT ${AERIAL_TEST_TIMEOUT_S}
                         SKIP_REGULAR_EXPRESSION "${AERIAL_GTEST_SKIP_REGEX}")
  endif()
endfunction()

file(GLOB AERIAL_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*_test.cpp)
foreach(src ${AERIAL_CORE_TESTS})
  aerial_add_gtest(${src} aerial_core)
endforeach()
file(GLOB AERIAL_CAPI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/*_test.cpp)
foreach(src ${AERIAL_CAPI_TESTS})
  aerial_add_gtest(${src} aerial)
endforeach()
# the tools library's response recovery and HDR merge (tools/)
target_link_libraries(response_recovery_test PRIVATE aerial_tools)
# writes crafted EXR files (a data window far from the origin) with OpenEXR's own API
target_link_libraries(image_overflow_test PRIVATE OpenEXR::OpenEXR)
# writes and reads its reference files with OpenEXR's own API
target_link_libraries(exr_uncompressed_test PRIVATE OpenEXR::OpenEXR)
# reads the LUT EXR's header attributes and pixels back with OpenEXR
target_link_libraries(lut_exr_test PRIVATE OpenEXR::OpenEXR)
# writes PNGs of every colour type with libpng itself, and fixes a CRC with zlib's crc32
target_link_libraries(image_codecs_test PRIVATE PNG::PNG ZLIB::ZLIB)
# writes its test video and PNG frames with OpenCV itself (the core links neither imgcodecs nor videoio)
target_link_libraries(video_reader_test PRIVATE opencv_imgcodecs opencv_videoio)
# writes an MJPG/AVI video with OpenCV's VideoWriter, then cuts it short; the
# media component reads it (found next to libaerial)
target_link_libraries(video_truncated_test PRIVATE opencv_core opencv_videoio)
if(TARGET aerial_cli)
  add_dependencies(video_truncated_test aerial_cli)
endif()
# writes its MJPG/AVI video with OpenCV's VideoWriter and its depth EXRs with OpenEXR
target_link_libraries(hostile_inputs_test PRIVATE opencv_core opencv_videoio OpenEXR::OpenEXR)

file(GLOB AERIAL_C_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/c/*_test.c)
foreach(src ${AERIAL_C_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(c_${name} ${src})
  target_link_libraries(c_${name} PRIVATE aerial m)
  target_compile_definitions(c_${name} PRIVATE AERIAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(c_${name} PRIVATE -std=c99 -Wall -Wextra -Werror -pedantic)
  add_test(NAME c.${name} COMMAND c_${name})
  set_tests_properties(c.${name} PROPERTIES LABELS "c")
endforeach()

# The struct-size probe's tables (every extensible struct's fields, every entry point taking one)
# come from clang-14's AST of aerial.h (tests/abi/header_model.py --fields-header), regenerated when
# the header changes. Without clang-14 the probe is built to fail, saying so (never skipped).
find_program(AERIAL_CLANG_14 clang-14)
find_program(AERIAL_PROBE_PYTHON NAMES python3)
set(_aerial_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/abi-generated)
if(AERIAL_CLANG_14 AND AERIAL_PROBE_PYTHON)
  add_custom_command(
    OUTPUT ${_aerial_probe_dir}/probe_fields.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_aerial_probe_dir}
    COMMAND ${CMAKE_COMMAND} -E env AERIAL_CLANG=${AERIAL_CLANG_14} CC=${CMAKE_C_COMPILER}
            ${AERIAL_PROBE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/abi/header_model.py
            --build ${PROJECT_BINARY_DIR} --fields-header ${_aerial_probe_dir}/probe_fields.h
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/abi/header_model.py
            ${PROJECT_SOURCE_DIR}/capi/include/aerial/aerial.h
            ${PROJECT_SOURCE_DIR}/core/common/constants.h ${AERIAL_GENERATED_DIR}/aerial/version.h
    COMMENT "struct-size probe tables from the AST of aerial.h")
  target_sources(c_struct_size_probe_test PRIVATE ${_aerial_probe_dir}/probe_fields.h)
  target_include_directories(c_struct_size_probe_test PRIVATE ${_aerial_probe_dir})
else()
  message(WARNING "clang-14 or python3 not found: c.struct_size_probe_test will fail (apt-get install clang-14)")
  target_compile_definitions(c_struct_size_probe_test PRIVATE AERIAL_PROBE_NO_MODEL)
endif()
set_tests_properties(c.struct_size_probe_test PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# No default, bound or enum value is written twice: the grep over core/, capi/src and
# bindings/ for the header's constants and documented defaults, from the header model (clang-14).
# Without clang-14 or python3 it fails, saying so.
add_test(NAME abi.single_definition
         COMMAND ${CMAKE_COMMAND} -E env AERIAL_CLANG=${AERIAL_CLANG_14} CC=${CMAKE_C_COMPILER}
                 ${AERIAL_PROBE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/abi/single_definition_test.py
                 --build ${PROJECT_BINARY_DIR})
set_tests_properties(abi.single_definition PROPERTIES LABELS "c")

# The product speaks of itself: no tracked file tells the history of its making (the words are
# listed in tests/abi/narrative_test.py; history is in the commit messages). Standard library only;
# the reasoned exceptions are tests/abi/narrative_allowlist.txt.
add_test(NAME abi.narrative
         COMMAND ${AERIAL_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/abi/narrative_test.py
                 --root ${PROJECT_SOURCE_DIR})
set_tests_properties(abi.narrative PROPERTIES LABELS "c")
# Dependencies point one way: core/ never includes capi/, core/common/ no other core
# folder, and each core folder only the folders before it in the test's ORDER (its #include scan).
add_test(NAME layering.includes
         COMMAND ${AERIAL_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layering/include_layering_test.py)
set_tests_properties(layering.includes PROPERTIES LABELS "c")

# The public header compiles as strict C99 on its own.
add_library(aerial_header_c99 OBJECT abi/header_c99.c)
target_link_libraries(aerial_header_c99 PRIVATE aerial)
target_compile_options(aerial_header_c99 PRIVATE -std=c99 -Wall -Wextra -Werror -pedantic)

# Only aerial_* symbols leave libaerial; the media component exports its one entry point.
add_test(NAME abi.exported_symbols
         COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:aerial> -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_exports.cmake)
set_tests_properties(abi.exported_symbols PROPERTIES LABELS "c")
if(TARGET aerial_media)
  add_test(NAME abi.media_exported_symbols
           COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:aerial_media> -DONLY=aerial_media_module
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_exports.cmake)
  set_tests_properties(abi.media_exported_symbols PROPERTIES LABELS "c")
endif()

# One version story: the SONAME is libaerial.so.<AERIAL_ABI_VERSION>, and the header, aerial.pc,
# the CMake package files, the Python and C# packages, CHANGELOG.md and `aerial --version` state the
# release and ABI versions CMakeLists.txt defines (tests/abi/check_versions.cmake).
set(_aerial_version_cli)
if(TARGET aerial_cli)
  set(_aerial_version_cli -DCLI=$<TARGET_FILE:aerial_cli>)
endif()
add_test(NAME abi.versions
         COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:aerial> -DVERSION=${PROJECT_VERSION}
                 -DABI=${AERIAL_ABI_VERSION} -DROOT=${PROJECT_SOURCE_DIR}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR} -DGENERATED=${AERIAL_GENERATED_DIR}
                 ${_aerial_version_cli}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_versions.cmake)
set_tests_properties(abi.versions PROPERTIES LABELS "c")

# No decoder of arbitrary bytes (cv::imdecode, cv::imread) in the product's sources.
add_test(NAME abi.no_generic_decoders
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/no_generic_decoders.cmake)
set_tests_properties(abi.no_generic_decoders PROPERTIES LABELS "c")

# A lean core: `ldd libaerial.so` printed, at most 40 entries.
set(_aerial_media_file)
if(TARGET aerial_media)
  set(_aerial_media_file -DMEDIA=$<TARGET_FILE:aerial_media>)
endif()
add_test(NAME abi.lean_core
         COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:aerial> ${_aerial_media_file} -DMAX=40
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/lean_core.cmake)
set_tests_properties(abi.lean_core PROPERTIES LABELS "c")

# Without the media component (AERIAL_MEDIA_MODULE names a file that does not exist):
# video files and capture return AERIAL_ERROR_UNSUPPORTED naming it; PNG, JPEG and EXR still work.
add_executable(c_media_absent abi/media_absent.c)
target_link_libraries(c_media_absent PRIVATE aerial)
target_compile_options(c_media_absent PRIVATE -std=c99 -Wall -Wextra -Werror -pedantic)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/media-absent)
add_test(NAME c.media_absent COMMAND c_media_absent ${CMAKE_CURRENT_BINARY_DIR}/media-absent)
set_tests_properties(c.media_absent PROPERTIES LABELS "c"
  ENVIRONMENT "AERIAL_MEDIA_MODULE=${CMAKE_CURRENT_BINARY_DIR}/media-absent/no-such-libaerial_media.so")

# The module search (tests/media/media_search.c): libaerial loaded through a relative path, then
# a chdir to a folder holding booby-trapped libaerial_media.so files; and a copy of libaerial in a
# folder of its own with an empty LD_LIBRARY_PATH entry. No trap is loaded.
add_library(aerial_test_media_trap MODULE media/media_trap.c)
add_library(aerial_test_media_stub MODULE media/media_stub.c)
target_include_directories(aerial_test_media_stub PRIVATE ${PROJECT_SOURCE_DIR})
add_executable(c_media_search media/media_search.c)
target_link_libraries(c_media_search PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(c_media_search PRIVATE -Wall -Wextra -Werror)
add_dependencies(c_media_search aerial aerial_test_media_trap)
set(_aerial_real_media)
if(TARGET aerial_media)
  set(_aerial_real_media $<TARGET_FILE:aerial_media>)
endif()
add_test(NAME c.media_search_relative_library
         COMMAND c_media_search relative $<TARGET_FILE:aerial> $<TARGET_FILE:aerial_test_media_trap>
                 ${CMAKE_CURRENT_BINARY_DIR}/media-search-relative ${_aerial_real_media})
add_test(NAME c.media_search_empty_ld_library_path
         COMMAND c_media_search lonely $<TARGET_FILE:aerial> $<TARGET_FILE:aerial_test_media_trap>
                 ${CMAKE_CURRENT_BINARY_DIR}/media-search-lonely)
set_tests_properties(c.media_search_relative_library PROPERTIES LABELS "c")
set_tests_properties(c.media_search_empty_ld_library_path PROPERTIES LABELS "c"
                     ENVIRONMENT "LD_LIBRARY_PATH=:")
# A media component is checked, not trusted (tests/capi/media_module_test.cpp, with the stub module
# tests/media/media_stub.c).
target_compile_definitions(media_module_test PRIVATE
                           AERIAL_TEST_MEDIA_STUB="$<TARGET_FILE:aerial_test_media_stub>")
add_dependencies(media_module_test aerial_test_media_stub)
# Build-tree runpaths: relative to $ORIGIN, no empty entry (tests/abi/check_runpaths.cmake).
add_test(NAME abi.runpaths
         COMMAND ${CMAKE_COMMAND} "-DDIRS=${PROJECT_BINARY_DIR};${PROJECT_BINARY_DIR}/bin;${CMAKE_CURRENT_BINARY_DIR}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_runpaths.cmake)
set_tests_properties(abi.runpaths PROPERTIES LABELS "c")

# CLI contract tests (shell scripts driving bin/aerial). Their Python helpers run $AERIAL_PYTHON when
# this is set (.ci/test.sh: the test venv, which has numpy/pvlib), else python3 on PATH (the cache
# variable is defined in the top-level CMakeLists.txt, with AERIAL_TEST_PYTHON).
file(GLOB AERIAL_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.sh)
foreach(src ${AERIAL_CLI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${src} $<TARGET_FILE:aerial_cli>)
  # a script that cannot run its check says "SKIP: why" and exits 0: ctest reports it skipped
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli" SKIP_REGULAR_EXPRESSION "SKIP: ")
  if(AERIAL_PYTHON)
    set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "AERIAL_PYTHON=${AERIAL_PYTHON}")
  endif()
endforeach()
# Tests that load libaerial into Python (ctypes) cannot run a sanitizer build (the ASan runtime must
# come first in the process): labelled so the ASan job can leave them out.
if(TEST cli.sun_pvlib_test)
  set_tests_properties(cli.sun_pvlib_test PROPERTIES LABELS "cli;python")
endif()

# Executed examples: every ```sh / ```python / ```c block of README.md and the bindings READMEs
# (tests/cli/docs_examples.sh). The Python one loads libaerial into Python: labelled python.
add_test(NAME cli.docs_examples_sh COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/docs_examples.sh sh
         $<TARGET_FILE:aerial_cli>)
set_tests_properties(cli.docs_examples_sh PROPERTIES LABELS "cli")
add_test(NAME c.docs_examples_c COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/docs_examples.sh c
         ${CMAKE_C_COMPILER} ${PROJECT_BINARY_DIR} $<TARGET_FILE:aerial>
         "${PROJECT_SOURCE_DIR}/capi/include:${PROJECT_BINARY_DIR}/generated" "${AERIAL_SANITIZE}")
set_tests_properties(c.docs_examples_c PROPERTIES LABELS "c")
add_test(NAME cli.docs_examples_python COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/docs_examples.sh
         python ${AERIAL_TEST_PYTHON} $<TARGET_FILE_DIR:aerial>)
# exit 77: no numpy in that interpreter (skipped, not passed)
set_tests_properties(cli.docs_examples_python PROPERTIES LABELS "cli;python" SKIP_RETURN_CODE 77)

# Fuzz targets (tests/fuzz/fuzz_<name>.cpp): with clang + AERIAL_BUILD_FUZZ, libFuzzer binaries;
# otherwise a deterministic mutation driver, registered as tests (and run under ASan/UBSan in CI).
file(GLOB AERIAL_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
foreach(src ${AERIAL_FUZZ_TARGETS})
  get_filename_component(name ${src} NAME_WE)
  # the C ABI targets link libaerial; fuzz_cli_args compiles the CLI's flag parser into itself
  set(_extra)
  if(name MATCHES "attenuation|tracker|image_load")
    set(_link aerial)
  elseif(name MATCHES "cli_args")
    set(_link aerial)
    set(_extra ${PROJECT_SOURCE_DIR}/samples/aerial/cli.c)
  else()
    set(_link aerial_core)
  endif()
  # the fixed CI budget: mutated inputs per target (the tracker's inputs each run up to 8 updates)
  set(_runs 200000)
  if(name MATCHES "tracker")
    set(_runs 1000)
  elseif(name MATCHES "image_load")
    set(_runs 5000)  # each run writes, decodes and removes a file
  endif()
  if(AERIAL_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_executable(${name} ${src} ${_extra})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${src} ${_extra} fuzz/standalone_main.cpp)
  endif()
  target_link_libraries(${name} PRIVATE ${_link})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # each target's seeds: tests/fuzz/corpus/<target>/ (tests/fuzz/make_corpus.py writes the ones
  # that replay the hostile inputs)
  file(GLOB _corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name}/*)
  add_test(NAME fuzz.${name} COMMAND ${name} -runs=${_runs} ${_corpus})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz")
endforeach()

# The hostile-input corpus (tests/fuzz/hostile_corpus.py): crafted images, videos, calibration
# and CSV files, and files that are not regular files, each run through the CLI, which must refuse
# it with a message within 5 s and 1 GB of peak RSS (in the ASan build too: labelled fuzz).
if(TARGET aerial_cli)
  string(REPLACE ";" "," _aerial_corpus_sanitize "${AERIAL_SANITIZE}")
  add_test(NAME fuzz.hostile_corpus
           COMMAND ${AERIAL_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/hostile_corpus.py
                   --cli $<TARGET_FILE:aerial_cli> --sanitize=${_aerial_corpus_sanitize})
  set_tests_properties(fuzz.hostile_corpus PROPERTIES LABELS "fuzz")
endif()

# The C samples run as tests (each exits non-zero when its own check fails).
if(AERIAL_BUILD_SAMPLES)
  file(GLOB AERIAL_SAMPLE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/samples/*.c)
  foreach(src ${AERIAL_SAMPLE_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_test(NAME sample.${name} COMMAND sample_${name})
    set_tests_properties(sample.${name} PROPERTIES LABELS "c")
  endforeach()
endif()

# The installed tree (tests/install/check.cmake): headers, pkg-config (the README's one-line compile),
# find_package(aerial), and the installed CLI's relocatable runtime path, all with LD_LIBRARY_PATH unset.
find_program(AERIAL_PKG_CONFIG NAMES pkg-config pkgconf)
if(AERIAL_BUILD_SAMPLES)
  set(_aerial_install_cli ON)
else()
  set(_aerial_install_cli OFF)
endif()
add_test(NAME install.tree
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check -DC_COMPILER=${CMAKE_C_COMPILER}
                 -DPKG_CONFIG=${AERIAL_PKG_CONFIG} -DCLI=${_aerial_install_cli} -DVERSION=${PROJECT_VERSION}
                 -DABI=${AERIAL_ABI_VERSION}
                 -DMEDIA=${AERIAL_WITH_MEDIA}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check.cmake)
# (the consumer is not built with sanitizers: labelled "install" so the ASan job leaves it out)
set_tests_properties(install.tree PROPERTIES LABELS "install" RUN_SERIAL TRUE)

# ctest.every_test_has_a_timeout: every test of the build tree (this folder's, the benchmarks',
# the discovered GoogleTest cases) has a TIMEOUT property (ctest --show-only=json-v1).
add_test(NAME ctest.every_test_has_a_timeout
         COMMAND ${CMAKE_COMMAND} -DCTEST=${CMAKE_CTEST_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -P ${PROJECT_SOURCE_DIR}/.ci/check_test_timeouts.cmake)
set_tests_properties(ctest.every_test_has_a_timeout PROPERTIES LABELS "c")

# The default TIMEOUT on every test registered above without one.
get_property(_aerial_tests DIRECTORY PROPERTY TESTS)
foreach(_t ${_aerial_tests})
  get_test_property(${_t} TIMEOUT _aerial_timeout)
  if(NOT _aerial_timeout)
    set_tests_properties(${_t} PROPERTIES TIMEOUT ${AERIAL_TEST_TIMEOUT_S})
  endif()
endforeach()
