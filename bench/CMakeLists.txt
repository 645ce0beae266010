# Benchmarks: bench/<name>_bench.cpp → bin/<name>_bench (Google Benchmark, links aerial_core) and
# bench/<name>_capi_bench.cpp → links only libaerial. Python comparison scripts sit beside them.
file(GLOB AERIAL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${AERIAL_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  if(name MATCHES "_capi_bench$")
    target_link_libraries(${name} PRIVATE aerial benchmark::benchmark)
  else()
    target_link_libraries(${name} PRIVATE aerial_core benchmark::benchmark)
  endif()
  # estimate_bench compares with a full ceres::Problem: libceres itself (the core uses Ceres
  # header-only and never links it)
  if(name STREQUAL "estimate_bench")
    target_link_libraries(${name} PRIVATE Ceres::ceres)
  endif()
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE AERIAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# bench/render_compare.py reads render_bench's cases by name: a smoke run (both frame sizes, one
# repetition, short cases) so that a case it cannot read, or a table row it cannot fill, fails
# here. Its goals are printed, not asserted: timings are not tests (bench/RESULTS.md has the
# figures). Python with numpy (AERIAL_TEST_PYTHON, top-level CMakeLists.txt); exit 77 (no numpy)
# is a skip. Labelled python: the sanitizer job leaves it out.
if(TARGET render_bench)
  add_test(NAME bench.render_compare_smoke
           COMMAND ${AERIAL_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/render_compare.py
                   --bench $<TARGET_FILE:render_bench> --repetitions 1 --min-time 0.01)
  set_tests_properties(bench.render_compare_smoke PROPERTIES LABELS "bench;python"
                       SKIP_RETURN_CODE 77)
endif()

# bench/quiet_run.py probes the machine and runs render_compare.py in quiet windows: a smoke run
# whose limits every probe meets (one run of --quick, short cases), so that a probe case
# render_bench no longer reports, or a run that fails, fails here.
if(TARGET render_bench)
  add_test(NAME bench.quiet_run_smoke
           COMMAND ${AERIAL_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/quiet_run.py
                   --bench $<TARGET_FILE:render_bench> --out ${CMAKE_CURRENT_BINARY_DIR}/quiet-runs
                   --runs 1 --interval 0 --memcpy-ms 1e9 --float-ms 1e9
                   -- --quick --repetitions 1 --min-time 0.01)
  set_tests_properties(bench.quiet_run_smoke PROPERTIES LABELS "bench;python"
                       SKIP_RETURN_CODE 77)
endif()

# bench/kernel_ab.py builds the fast kernels of a git revision beside the working tree's and times
# them call by call (bench/NOTES.md): a smoke run against HEAD (the AVX2 set, a few repetitions)
# so that a header change that breaks its build, or a kernel change that changes bytes without
# saying so, fails here. Skipped (77) outside a git checkout or on a CPU without AVX2; labelled
# python so that the sanitizer job, whose libaerial_core.a it cannot link, leaves it out.
if(TARGET aerial_core)
  add_test(NAME bench.kernel_ab_smoke
           COMMAND ${AERIAL_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kernel_ab.py HEAD --isa avx2
                   --build ${CMAKE_BINARY_DIR} --repetitions 3)
  set_tests_properties(bench.kernel_ab_smoke PROPERTIES LABELS "bench;python" SKIP_RETURN_CODE 77)
  # Its test of the comment-only comparison that lets a pair through a core/ change outside the
  # kernels (comments judged alike, any code change, one inside a string literal included, not).
  add_test(NAME bench.kernel_ab_comment_filter
           COMMAND ${AERIAL_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kernel_ab.py HEAD
                   --build ${CMAKE_BINARY_DIR} --check-comment-filter)
  set_tests_properties(bench.kernel_ab_comment_filter PROPERTIES LABELS "bench;python"
                       SKIP_RETURN_CODE 77)
endif()

# bench/cli_wall.py times `aerial apply` end to end against its kernel time (bench/RESULTS.md):
# a smoke run on a small image, one repetition per row, so that a CLI flag it passes or a --json
# key it reads that changes fails here. Timings are printed, not asserted.
if(TARGET aerial_cli)
  add_test(NAME bench.cli_wall_smoke
           COMMAND ${AERIAL_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_wall.py
                   --aerial $<TARGET_FILE:aerial_cli> --size 256x144 --repetitions 1 --png-levels)
  set_tests_properties(bench.cli_wall_smoke PROPERTIES LABELS "bench;python")
endif()

# Every test has a TIMEOUT (ctest.every_test_has_a_timeout, tests/CMakeLists.txt, checks it): the
# default on each benchmark smoke test registered above without one.
set(AERIAL_BENCH_TEST_TIMEOUT_S 300 CACHE STRING "default ctest TIMEOUT (seconds) of the bench tests")
get_property(_aerial_bench_tests DIRECTORY PROPERTY TESTS)
foreach(_t ${_aerial_bench_tests})
  get_test_property(${_t} TIMEOUT _aerial_timeout)
  if(NOT _aerial_timeout)
    set_tests_properties(${_t} PROPERTIES TIMEOUT ${AERIAL_BENCH_TEST_TIMEOUT_S})
  endif()
endforeach()
