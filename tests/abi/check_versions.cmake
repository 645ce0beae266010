# One version story (README "Versions"): CMakeLists.txt defines the release version (project
# VERSION) and the ABI version (AERIAL_ABI_VERSION) once; everything else that states either must
# agree, or this test fails naming the copy:
#   - the shared library's SONAME is libaerial.so.<ABI> (objdump -p, else readelf -d);
#   - the generated aerial/version.h: AERIAL_ABI_VERSION <ABI>u, AERIAL_VERSION_STRING "<VERSION>";
#   - the build tree's aerial.pc: Version <VERSION>, abi_version <ABI>;
#   - aerialConfigVersion.cmake: PACKAGE_VERSION <VERSION>, and aerialConfig.cmake sets
#     aerial_ABI_VERSION <ABI>;
#   - the Python package: pyproject.toml version and aerial.__version__ <VERSION>, _native.py
#     EXPECTED_ABI_VERSION <ABI>; the C# package: package.json version <VERSION>,
#     AerialNative.cs ExpectedAbiVersion <ABI> (hand-written files, so checked, not generated);
#   - CHANGELOG.md's first release heading "## <VERSION> — ... (ABI <ABI>)";
#   - with CLI: `aerial --version` prints "aerial <VERSION> (ABI <ABI>)" (the loaded library's).
# Variables: LIB (libaerial), VERSION, ABI, ROOT (repository), BUILD_DIR, GENERATED (the folder of
# aerial/version.h), CLI (optional: the aerial program).
set(failures 0)
macro(expect what got want)
  if(NOT "${got}" STREQUAL "${want}")
    message(SEND_ERROR "${what}: '${got}', expected '${want}'")
    math(EXPR failures "${failures} + 1")
  else()
    message(STATUS "${what}: ${got}")
  endif()
endmacro()
# first match of REGEX (one capture group) in FILE, or "(missing)"
function(grab out file regex)
  if(NOT EXISTS "${file}")
    set(${out} "(no file ${file})" PARENT_SCOPE)
    return()
  endif()
  file(STRINGS "${file}" lines REGEX "${regex}" ENCODING UTF-8)
  list(LENGTH lines n)
  if(n EQUAL 0)
    set(${out} "(missing in ${file})" PARENT_SCOPE)
    return()
  endif()
  list(GET lines 0 line)
  string(REGEX REPLACE ".*${regex}.*" "\\1" value "${line}")
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

# the SONAME
find_program(OBJDUMP NAMES objdump)
find_program(READELF NAMES readelf)
if(OBJDUMP)
  execute_process(COMMAND ${OBJDUMP} -p ${LIB} OUTPUT_VARIABLE dump RESULT_VARIABLE rc)
elseif(READELF)
  execute_process(COMMAND ${READELF} -d ${LIB} OUTPUT_VARIABLE dump RESULT_VARIABLE rc)
else()
  message(FATAL_ERROR "neither objdump nor readelf found (apt-get install binutils)")
endif()
string(REGEX MATCH "SONAME[^\n]*" soname_line "${dump}")
string(REGEX REPLACE ".*(libaerial[^] \n]*).*" "\\1" soname "${soname_line}")
expect("SONAME of ${LIB}" "${soname}" "libaerial.so.${ABI}")

grab(h_abi ${GENERATED}/aerial/version.h "#define AERIAL_ABI_VERSION ([0-9]+)u")
expect("aerial/version.h AERIAL_ABI_VERSION" "${h_abi}" "${ABI}")
grab(h_ver ${GENERATED}/aerial/version.h "#define AERIAL_VERSION_STRING \"([^\"]*)\"")
expect("aerial/version.h AERIAL_VERSION_STRING" "${h_ver}" "${VERSION}")

grab(pc_ver ${BUILD_DIR}/aerial.pc "^Version: (.*)$")
expect("aerial.pc Version" "${pc_ver}" "${VERSION}")
grab(pc_abi ${BUILD_DIR}/aerial.pc "^abi_version=(.*)$")
expect("aerial.pc abi_version" "${pc_abi}" "${ABI}")

if(EXISTS ${BUILD_DIR}/aerialConfigVersion.cmake)
  set(PACKAGE_FIND_VERSION ${VERSION})  # as find_package(aerial <VERSION>) would ask
  string(REPLACE "." ";" _parts "${VERSION}")
  list(GET _parts 0 PACKAGE_FIND_VERSION_MAJOR)
  list(GET _parts 1 PACKAGE_FIND_VERSION_MINOR)
  list(GET _parts 2 PACKAGE_FIND_VERSION_PATCH)
  include(${BUILD_DIR}/aerialConfigVersion.cmake)
  expect("aerialConfigVersion.cmake PACKAGE_VERSION" "${PACKAGE_VERSION}" "${VERSION}")
  expect("aerialConfigVersion.cmake compatible with ${VERSION}" "${PACKAGE_VERSION_COMPATIBLE}"
         "TRUE")
  grab(cfg_abi ${BUILD_DIR}/aerialConfig.cmake "set\\(aerial_ABI_VERSION ([0-9]+)\\)")
  expect("aerialConfig.cmake aerial_ABI_VERSION" "${cfg_abi}" "${ABI}")
endif()  # (not written by a wheel build)

grab(py_ver ${ROOT}/bindings/python/pyproject.toml "^version = \"([^\"]*)\"")
expect("bindings/python/pyproject.toml version" "${py_ver}" "${VERSION}")
grab(py_init ${ROOT}/bindings/python/aerial/__init__.py "^__version__ = \"([^\"]*)\"")
expect("bindings/python/aerial/__init__.py __version__" "${py_init}" "${VERSION}")
grab(py_abi ${ROOT}/bindings/python/aerial/_native.py "^EXPECTED_ABI_VERSION = ([0-9]+)")
expect("bindings/python/aerial/_native.py EXPECTED_ABI_VERSION" "${py_abi}" "${ABI}")
grab(cs_ver ${ROOT}/bindings/csharp/package.json "^  \"version\": \"([^\"]*)\"")
expect("bindings/csharp/package.json version" "${cs_ver}" "${VERSION}")
grab(cs_abi ${ROOT}/bindings/csharp/Runtime/Native/AerialNative.cs
     "const uint ExpectedAbiVersion = ([0-9]+);")
expect("bindings/csharp AerialNative.cs ExpectedAbiVersion" "${cs_abi}" "${ABI}")

grab(cl ${ROOT}/CHANGELOG.md "^## ([^ ]+ .*\\(ABI [0-9]+\\))")
string(REGEX REPLACE "^([^ ]+) .*" "\\1" cl_ver "${cl}")
string(REGEX REPLACE ".*\\(ABI ([0-9]+)\\)$" "\\1" cl_abi "${cl}")
expect("CHANGELOG.md first release heading: version" "${cl_ver}" "${VERSION}")
expect("CHANGELOG.md first release heading: ABI" "${cl_abi}" "${ABI}")

if(CLI)
  execute_process(COMMAND ${CLI} --version OUTPUT_VARIABLE cli_out RESULT_VARIABLE rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  expect("aerial --version" "${cli_out}" "aerial ${VERSION} (ABI ${ABI})")
endif()

if(failures GREATER 0)
  message(FATAL_ERROR
          "${failures} version mismatch(es): CMakeLists.txt says release ${VERSION}, ABI ${ABI}")
endif()
message(STATUS "versions agree: release ${VERSION}, ABI ${ABI} (libaerial.so.${ABI})")
