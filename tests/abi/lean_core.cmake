# The core library's dependencies (a lean core). Prints `ldd libaerial.so`, its entry count and
# the list, and fails above MAX (default 40) or when libaerial itself needs (ELF NEEDED, readelf -d)
# a library outside ALLOWED below. Video files and libcamera are in the media component
# (libaerial_media.so, dlopen()ed on first use), which is measured and printed too, for comparison,
# but not limited.
# Run: cmake -DLIB=path/libaerial.so [-DMEDIA=path/libaerial_media.so] [-DMAX=40] -P this.
if(NOT MAX)
  set(MAX 40)
endif()
# The libraries libaerial may name itself (its transitive ones are bounded by MAX): OpenCV core,
# imgproc and calib3d (the lean core's OpenCV; calib3d's own features2d and flann are named too
# where the linker keeps unused entries, as in the sanitizer builds), OpenEXR (and Imath,
# IlmThread, Iex), libpng16 and libjpeg (PNG and JPEG files), zlib (OpenEXR's too), the C/C++
# runtime, and the sanitizers' runtimes in an AERIAL_SANITIZE build.
set(ALLOWED libopencv_core libopencv_imgproc libopencv_calib3d libopencv_features2d libopencv_flann
    libOpenEXR libImath libIlmThread libIex libpng16 libjpeg libz
    libstdc[+][+] libm libgcc_s libc libdl libpthread librt ld-linux
    libasan libubsan libtsan liblsan)
function(ldd_list lib outvar)
  execute_process(COMMAND ldd ${lib} OUTPUT_VARIABLE out RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ldd ${lib} failed (${rc}): ${err}")
  endif()
  string(STRIP "${out}" out)
  string(REPLACE "\n" ";" lines "${out}")
  set(${outvar} "${lines}" PARENT_SCOPE)
endfunction()

ldd_list(${LIB} core)
list(LENGTH core n)
string(REPLACE ";" "\n  " shown "${core}")
message("ldd ${LIB} | wc -l = ${n} (limit ${MAX}):\n  ${shown}")
foreach(line ${core})
  if(line MATCHES "libopencv_(imgcodecs|videoio)|libcamera|libceres|libglog|libgflags|libav(codec|format)")
    message(FATAL_ERROR "the core library links a media/solver library: ${line}")
  endif()
endforeach()
find_program(READELF readelf)
if(NOT READELF)
  message(FATAL_ERROR "readelf not found (binutils): the direct dependencies cannot be checked")
endif()
execute_process(COMMAND ${READELF} -d ${LIB} OUTPUT_VARIABLE dyn RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -d ${LIB} failed (${rc})")
endif()
string(REGEX MATCHALL "\\(NEEDED\\)[^[]*\\[[^]]*\\]" needed "${dyn}")
string(REPLACE ";" "|" allowed_re "${ALLOWED}")
foreach(entry ${needed})
  string(REGEX REPLACE ".*\\[(.*)\\]" "\\1" soname "${entry}")
  if(NOT soname MATCHES "^(${allowed_re})([-.][^/]*)?\\.so")
    message(FATAL_ERROR "libaerial needs ${soname}, which is not in the allowed list (${ALLOWED})")
  endif()
  message("needed: ${soname}")
endforeach()
if(MEDIA AND EXISTS ${MEDIA})
  ldd_list(${MEDIA} media)
  list(LENGTH media nm)
  message("ldd ${MEDIA} | wc -l = ${nm} (the optional media component: not limited)")
endif()
if(n GREATER MAX)
  message(FATAL_ERROR "libaerial has ${n} ldd entries, more than ${MAX}")
endif()
message("lean core: ${n} <= ${MAX} ldd entries")
