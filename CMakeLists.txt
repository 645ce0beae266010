cmake_minimum_required(VERSION 3.22)

# The two version numbers, defined here only (README "Versions"; tests/abi/check_versions.cmake
# fails when any copy disagrees):
# - the release version (project VERSION): aerial_version_string(), aerial.pc, aerialConfigVersion,
#   the Python wheel and the C# package;
# - the ABI version, one integer bumped on any incompatible change of aerial.h (CHANGELOG.md says
#   why): AERIAL_ABI_VERSION and aerial_abi_version() (cmake/version.h.in), and the shared
#   library's SOVERSION, so the SONAME is libaerial.so.<ABI version>.
project(aerial VERSION 1.0.0 LANGUAGES C CXX
        DESCRIPTION "Turbidity-based aerial perspective for outdoor mixed reality")
set(AERIAL_ABI_VERSION 1)

# compile_commands.json in the build tree: bench/kernel_ab.py compiles the render kernels with
# the very command the build uses (and editors find the include paths).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(CMakeDependentOption)
include(FeatureSummary)
include(GNUInstallDirs)

# The media component (libaerial_media.so, a module libaerial loads on first use): video files
# (opencv_videoio) and, with AERIAL_WITH_LIBCAMERA, camera capture. The core library never links
# them (a lean core); PNG (libpng, zlib), JPEG (libjpeg) and EXR (OpenEXR) are in the core.
option(AERIAL_WITH_MEDIA "Build the media component libaerial_media (video, capture)" ON)
set(AERIAL_WITH_LIBCAMERA "AUTO" CACHE STRING "Camera capture through libcamera (in the media component): ON, OFF or AUTO")
set_property(CACHE AERIAL_WITH_LIBCAMERA PROPERTY STRINGS ON OFF AUTO)
set(AERIAL_SANITIZE "" CACHE STRING "Sanitizers for all targets, e.g. 'address;undefined'")
option(AERIAL_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(AERIAL_BUILD_SAMPLES "Build the aerial CLI and C samples" ON)
option(AERIAL_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(BUILD_TESTING "Build the tests" ON)
# The Python wheel (bindings/python, scikit-build-core, which sets SKBUILD): install only libaerial,
# as one rpath-free file aerial/_lib/libaerial.so.<ABI version> inside the package (no headers,
# CMake or pkg-config files, no programs).
if(DEFINED SKBUILD)
  set(_aerial_wheel_default ON)
else()
  set(_aerial_wheel_default OFF)
endif()
option(AERIAL_PYTHON_WHEEL "Install only libaerial, into the Python package's aerial/_lib" ${_aerial_wheel_default})

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
# Installed programs (the aerial CLI, samples) find libaerial relative to themselves,
# $ORIGIN/../lib (bin → lib of the same prefix), so an installed tree runs wherever it is copied
# or installed (--prefix) with no LD_LIBRARY_PATH. libaerial itself gets no runtime path (below).
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(_aerial_rpath "${CMAKE_INSTALL_LIBDIR}")
else()
  file(RELATIVE_PATH _aerial_bin_to_lib /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_LIBDIR})
  if(APPLE)
    set(_aerial_rpath "@loader_path/${_aerial_bin_to_lib}")
  else()
    set(_aerial_rpath "$ORIGIN/${_aerial_bin_to_lib}")
  endif()
endif()
set(CMAKE_INSTALL_RPATH "${_aerial_rpath}")
# Build-tree programs and tests find libaerial through $ORIGIN-relative runpaths (the build
# folder can move). No runpath may have an empty entry ("dir:" : the loader reads it as the
# working directory), and CMake pads the build-tree runpath of a target whose install rewrites it
# with a trailing ':': so no built target's runpath is rewritten at install. libaerial and the
# media component have none; the installed CLI is linked with its install runpath
# (samples/CMakeLists.txt).
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(AERIAL_SANITIZE)
  # "thread" (ThreadSanitizer, .ci/tsan.sh) cannot share a build with AddressSanitizer or LeakSanitizer.
  if("thread" IN_LIST AERIAL_SANITIZE AND ("address" IN_LIST AERIAL_SANITIZE OR "leak" IN_LIST AERIAL_SANITIZE))
    message(FATAL_ERROR "AERIAL_SANITIZE: 'thread' cannot be combined with 'address' or 'leak'")
  endif()
  string(REPLACE ";" "," _aerial_san "${AERIAL_SANITIZE}")
  add_compile_options(-fsanitize=${_aerial_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_aerial_san})
endif()

# --- dependencies (Debian bookworm packages; .ci/setup installs them) ---------------------------
if(AERIAL_WITH_MEDIA)
  find_package(OpenCV 4 CONFIG REQUIRED COMPONENTS core imgproc calib3d videoio)
else()
  find_package(OpenCV 4 CONFIG REQUIRED COMPONENTS core imgproc calib3d)
endif()
# Ceres is used header-only by the core (tiny_solver, jet: Eigen templates), so libceres and its
# glog/gflags/SuiteSparse/BLAS are never linked into libaerial; bench/ links Ceres::ceres itself.
find_package(Ceres 2 CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(OpenEXR 3 CONFIG REQUIRED)
find_package(PNG REQUIRED)   # libpng16: PNG decoding (core/io/png_decode.cpp)
find_package(JPEG REQUIRED)  # libjpeg(-turbo): JPEG decoding and encoding (core/io/jpeg_codec.cpp)
find_package(ZLIB REQUIRED)  # PNG encoding (core/io/png_encode.cpp)
find_package(Threads REQUIRED)
set_package_properties(OpenCV PROPERTIES TYPE REQUIRED PURPOSE "image I/O, projections, fisheye model")
set_package_properties(Ceres PROPERTIES TYPE REQUIRED PURPOSE "Levenberg–Marquardt turbidity fit")
set_package_properties(glm PROPERTIES TYPE REQUIRED PURPOSE "vector maths of sky directions")
set_package_properties(OpenEXR PROPERTIES TYPE REQUIRED PURPOSE "float images and textures")
set_package_properties(PNG PROPERTIES TYPE REQUIRED PURPOSE "PNG images")
set_package_properties(JPEG PROPERTIES TYPE REQUIRED PURPOSE "JPEG images")

set(AERIAL_HAVE_LIBCAMERA OFF)
if(NOT AERIAL_WITH_MEDIA AND AERIAL_WITH_LIBCAMERA STREQUAL "ON")
  message(FATAL_ERROR "AERIAL_WITH_LIBCAMERA=ON needs AERIAL_WITH_MEDIA=ON (capture lives in the media component)")
endif()
if(AERIAL_WITH_MEDIA AND NOT AERIAL_WITH_LIBCAMERA STREQUAL "OFF")
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(LIBCAMERA IMPORTED_TARGET libcamera)
  endif()
  if(LIBCAMERA_FOUND)
    set(AERIAL_HAVE_LIBCAMERA ON)
  elseif(AERIAL_WITH_LIBCAMERA STREQUAL "ON")
    message(FATAL_ERROR "AERIAL_WITH_LIBCAMERA=ON but libcamera was not found (apt-get install libcamera-dev)")
  endif()
endif()
add_feature_info(media AERIAL_WITH_MEDIA "libaerial_media: video files (OpenCV videoio)")
add_feature_info(libcamera AERIAL_HAVE_LIBCAMERA "camera capture through libcamera (in libaerial_media)")

# --- generated headers (into the build tree, never the source tree) ------------------------------
set(AERIAL_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
configure_file(cmake/version.h.in ${AERIAL_GENERATED_DIR}/aerial/version.h @ONLY)
# The numeric constants are the core's (core/common/constants.h, C99 macros); aerial.h includes
# them as "aerial/constants.h": copied here for the build tree, installed under that name below.
configure_file(core/common/constants.h ${AERIAL_GENERATED_DIR}/aerial/constants.h COPYONLY)

# --- core: C++17 implementation, no C ABI types ---------------------------------------------------
include(cmake/embed_text.cmake)
aerial_embed_text(${AERIAL_GENERATED_DIR}/embedded_tables.cpp aerial::embedded
  ${CMAKE_CURRENT_SOURCE_DIR}/core/spectral/data/cie1931_2deg_cmf_380_780_1nm.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/core/spectral/data/cie_d65_300_780_5nm.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/core/spectral/data/camera_canon_eos_5d_mark_ii_rawtoaces_380_780_5nm.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/core/spectral/data/camera_nikon_5100_npl_380_780_5nm.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/core/spectral/data/camera_sigma_sdmerill_npl_400_680_10nm.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/core/spectral/data/preetham_K_v4_300_800_1nm.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/core/sky/data/hosek_wilkie_xyz.csv)

file(GLOB_RECURSE AERIAL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
# core/media/ is the optional media component (a module of its own, below), not the core.
list(FILTER AERIAL_CORE_SOURCES EXCLUDE REGEX "/core/media/")
add_library(aerial_core STATIC ${AERIAL_CORE_SOURCES} ${AERIAL_GENERATED_DIR}/embedded_tables.cpp)
target_include_directories(aerial_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${AERIAL_GENERATED_DIR})
target_link_libraries(aerial_core PUBLIC opencv_core opencv_imgproc opencv_calib3d
  Eigen3::Eigen glm::glm OpenEXR::OpenEXR PNG::PNG JPEG::JPEG ZLIB::ZLIB Threads::Threads
  ${CMAKE_DL_LIBS})
target_include_directories(aerial_core SYSTEM PUBLIC
  $<BUILD_INTERFACE:$<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>>)
target_compile_options(aerial_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>
  $<$<AND:$<CONFIG:Release>,$<CXX_COMPILER_ID:GNU,Clang>>:-O3>
  # No code here relies on floating-point traps; without this GCC will not vectorise loops whose
  # float compares could trap (core/render/fast_exp.hpp).
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math>
  # No contraction of a·b + c into one fused multiply-add: the render kernels compiled for wider
  # instruction sets (core/render/fast_kernels_avx512.cpp: AVX-512 implies FMA) must give the
  # reference kernel's bits, and results must not depend on the CPU the library runs on.
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)

# --- media: the optional component libaerial_media.so (video files, libcamera) -------------------
# A MODULE that libaerial dlopen()s on first use (core/io/media.cpp: AERIAL_MEDIA_MODULE, then
# libaerial's own directory, then the default search path). It exports one symbol,
# aerial_media_module (core/io/media_api.h: a versioned table of C functions). It sits next to
# libaerial in the build tree, the install (lib/) and the Python wheel (aerial/_lib).
if(AERIAL_WITH_MEDIA)
  add_library(aerial_media MODULE core/media/media_module.cpp core/media/capture_libcamera.cpp)
  set_target_properties(aerial_media PROPERTIES PREFIX "lib" OUTPUT_NAME aerial_media
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} INSTALL_RPATH "")
  target_include_directories(aerial_media PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(aerial_media PRIVATE opencv_core opencv_imgproc opencv_videoio
                                             Threads::Threads)
  target_compile_options(aerial_media PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wno-unused-parameter>)
  if(AERIAL_HAVE_LIBCAMERA)
    target_link_libraries(aerial_media PRIVATE PkgConfig::LIBCAMERA)
    target_compile_definitions(aerial_media PRIVATE AERIAL_HAVE_LIBCAMERA=1)
  endif()
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    set(_aerial_media_map ${CMAKE_CURRENT_SOURCE_DIR}/core/media/export.linux.map)
    target_link_options(aerial_media PRIVATE "LINKER:--version-script=${_aerial_media_map}"
                        "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined")
    set_property(TARGET aerial_media APPEND PROPERTY LINK_DEPENDS ${_aerial_media_map})
  endif()
endif()

# --- capi: the shared library; validates and translates, computes nothing -------------------------
file(GLOB AERIAL_CAPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/src/*.cpp)
add_library(aerial SHARED ${AERIAL_CAPI_SOURCES})
target_include_directories(aerial PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/capi/include>
  $<BUILD_INTERFACE:${AERIAL_GENERATED_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aerial PRIVATE aerial_core)
target_compile_definitions(aerial PRIVATE AERIAL_BUILDING_LIBRARY=1)
target_compile_options(aerial PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
# SONAME libaerial.so.<ABI>; the file libaerial.so.<ABI>.<release>, e.g. libaerial.so.1.0.1.0
set_target_properties(aerial PROPERTIES VERSION ${AERIAL_ABI_VERSION}.${PROJECT_VERSION}
                      SOVERSION ${AERIAL_ABI_VERSION})
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  # Only aerial_* leaves the library: Debian's Ceres and glog are static archives whose symbols
  # would otherwise be exported (and clash with an application's own copies).
  set(_aerial_map ${CMAKE_CURRENT_SOURCE_DIR}/capi/src/export.linux.map)
  target_link_options(aerial PRIVATE "LINKER:--version-script=${_aerial_map}" "LINKER:--exclude-libs,ALL"
                      "LINKER:--no-undefined")
  set_property(TARGET aerial APPEND PROPERTY LINK_DEPENDS ${_aerial_map})
endif()
add_library(aerial::aerial ALIAS aerial)
if(TARGET aerial_media)
  add_dependencies(aerial aerial_media)  # whatever builds libaerial builds its media component
endif()
# Its dependencies are system libraries (or linked in statically): no runtime path of its own.
set_target_properties(aerial PROPERTIES INSTALL_RPATH "")

# --- install -------------------------------------------------------------------------------------
if(AERIAL_PYTHON_WHEEL)
  # A wheel cannot hold symlinks: one real file, libaerial.so.<ABI> (= its SONAME), no namelink.
  # scikit-build-core installs into the wheel's platlib, so aerial/_lib is inside the package.
  set_target_properties(aerial PROPERTIES VERSION ${AERIAL_ABI_VERSION})
  install(TARGETS aerial LIBRARY DESTINATION aerial/_lib NAMELINK_SKIP RUNTIME DESTINATION aerial/_lib)
  if(TARGET aerial_media)
    install(TARGETS aerial_media LIBRARY DESTINATION aerial/_lib)
  endif()
else()
  install(TARGETS aerial EXPORT aerialTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(TARGET aerial_media)
    install(TARGETS aerial_media LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
  # aerial.h includes aerial/constants.h (core/common/constants.h) and the generated
  # aerial/version.h: all go to <prefix>/include/aerial, so -I<prefix>/include (pkg-config --cflags
  # aerial) is all a compile needs.
  install(FILES capi/include/aerial/aerial.h ${AERIAL_GENERATED_DIR}/aerial/constants.h
          ${AERIAL_GENERATED_DIR}/aerial/version.h
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aerial)
  install(EXPORT aerialTargets NAMESPACE aerial:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerial)
  include(CMakePackageConfigHelpers)
  configure_package_config_file(cmake/aerialConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/aerialConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerial)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aerialConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aerialConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/aerialConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerial)
  # pkg-config: paths relative to the .pc file (${pcfiledir}), so `cmake --install --prefix ANY`
  # and a moved tree stay correct. libaerial links its dependencies privately and only the shared
  # library is installed: no Requires.private / Libs.private.
  foreach(_d LIBDIR INCLUDEDIR)
    if(IS_ABSOLUTE "${CMAKE_INSTALL_${_d}}")
      set(AERIAL_PC_${_d} "${CMAKE_INSTALL_${_d}}")
    else()
      set(AERIAL_PC_${_d} "\${prefix}/${CMAKE_INSTALL_${_d}}")
    endif()
  endforeach()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(AERIAL_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  else()
    file(RELATIVE_PATH _aerial_pc_up /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
    string(REGEX REPLACE "/$" "" _aerial_pc_up "${_aerial_pc_up}")
    set(AERIAL_PC_PREFIX "\${pcfiledir}/${_aerial_pc_up}")
  endif()
  configure_file(cmake/aerial.pc.in ${CMAKE_CURRENT_BINARY_DIR}/aerial.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aerial.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

# The tools library (tools/: response from exposure brackets, HDR merge; OpenCV photo), for the
# CLI and its tests; never part of libaerial.
if(AERIAL_BUILD_SAMPLES OR BUILD_TESTING)
  add_subdirectory(tools)
endif()
if(AERIAL_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
# The Python of the tests that need numpy (tests/: the executed README examples; bench/: the
# render_compare.py smoke run): $AERIAL_PYTHON (.ci/test.sh: the test venv), else the venv that
# .ci/venv.sh makes in build/venv, else python3 on PATH.
set(AERIAL_PYTHON "" CACHE FILEPATH
    "Python interpreter of the CLI, README-example and benchmark-script tests (empty: see above)")
if(AERIAL_PYTHON)
  set(AERIAL_TEST_PYTHON ${AERIAL_PYTHON})
elseif(EXISTS ${PROJECT_SOURCE_DIR}/build/venv/bin/python)
  set(AERIAL_TEST_PYTHON ${PROJECT_SOURCE_DIR}/build/venv/bin/python)
else()
  set(AERIAL_TEST_PYTHON python3)
endif()
if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AERIAL_BUILD_BENCH)
  find_package(benchmark CONFIG)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped (apt-get install libbenchmark-dev)")
  endif()
endif()

feature_summary(WHAT ALL)
